#pragma once
// The mode/step advisor: from the measured accuracy-versus-time study (results/accuracy_vs_time.csv,
// written by bench/accuracy_vs_time.cpp; a copy of the last measured one is docs/data/), the
// cheapest configuration -- reduction method, kept modes, integrator, step -- whose measured error
// on a named output is within a budget. One CSV format, read and written here.
#include <fstream>
#include <istream>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "flexcond/study/pendulum_study.hpp"

namespace flexcond::study {

/// The outputs a budget can be put on.
enum class Output {
  tip_position,  ///< max over the horizon of |tip - tip_ref| (m)
  frequency,     ///< max relative error of the link's first four eigenfrequencies
  energy,        ///< max |E(t) - E(0)| over the horizon, relative to M g L of the chain
};

inline const char* to_string(Output o) {
  switch (o) {
    case Output::tip_position: return "tip";
    case Output::frequency: return "frequency";
    case Output::energy: return "energy";
  }
  return "?";
}

/// One measured configuration of the study.
struct StudyPoint {
  std::string scene;  ///< "single" or "ten_link"
  reduction::Method method = reduction::Method::enhanced_craig_bampton;
  int modes = 0;
  Integrator integrator = Integrator::generalized_alpha;
  double step = 0.0;              ///< s, or DOPRI5's relative tolerance
  std::string status = "ok";      ///< the run's status (flexcond::to_string(Status))
  double tip_error = 0.0;         ///< m
  double frequency_error = 0.0;   ///< relative
  double energy_error = 0.0;      ///< relative to M g L
  double cost = 0.0;              ///< s of wall time per simulated second (median of repeats)
  double steps = 0.0;             ///< accepted steps per simulated second
  bool pareto = false;            ///< on the (cost, tip error) Pareto front of its scene

  bool ok() const noexcept { return status == "ok"; }
  double error(Output o) const noexcept {
    switch (o) {
      case Output::tip_position: return tip_error;
      case Output::frequency: return frequency_error;
      case Output::energy: return energy_error;
    }
    return tip_error;
  }
  RunConfig config(double horizon) const { return make_config(method, modes, integrator, step, horizon); }
};

inline constexpr std::string_view study_header =
    "scene,method,modes,integrator,step,status,tip_error_m,frequency_error,energy_error,wall_per_sim_s,"
    "steps_per_sim_s,pareto";

inline void write_point(std::ostream& os, const StudyPoint& p) {
  std::ostringstream line;
  line.precision(6);
  line << p.scene << ',' << reduction::to_string(p.method) << ',' << p.modes << ',' << to_string(p.integrator) << ','
       << p.step << ',' << p.status << ',' << p.tip_error << ',' << p.frequency_error << ',' << p.energy_error << ','
       << p.cost << ',' << p.steps << ',' << (p.pareto ? 1 : 0) << '\n';
  os << line.str();
}

namespace detail {
inline reduction::Method parse_method(const std::string& s) {
  for (reduction::Method m : {reduction::Method::normal_modes, reduction::Method::craig_bampton,
                              reduction::Method::enhanced_craig_bampton})
    if (s == reduction::to_string(m)) return m;
  throw std::invalid_argument("flexcond::study: unknown reduction method '" + s + "' in the study CSV");
}
inline Integrator parse_integrator(const std::string& s) {
  for (Integrator i : {Integrator::generalized_alpha, Integrator::rk4, Integrator::dopri5, Integrator::real_time,
                       Integrator::real_time_one})
    if (s == to_string(i)) return i;
  throw std::invalid_argument("flexcond::study: unknown integrator '" + s + "' in the study CSV");
}
}  // namespace detail

/// The points of a study CSV (header line study_header). Throws std::invalid_argument with the
/// line number on a malformed line.
inline std::vector<StudyPoint> read_study(std::istream& is) {
  std::string line;
  if (!std::getline(is, line) || line != study_header)
    throw std::invalid_argument("flexcond::study: not a study CSV (first line must be '" + std::string(study_header) + "')");
  std::vector<StudyPoint> out;
  for (int n = 2; std::getline(is, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() != 12) throw std::invalid_argument("flexcond::study: line " + std::to_string(n) + " has " +
                                                    std::to_string(f.size()) + " fields, 12 expected");
    try {
      StudyPoint p;
      p.scene = f[0];
      p.method = detail::parse_method(f[1]);
      p.modes = std::stoi(f[2]);
      p.integrator = detail::parse_integrator(f[3]);
      p.step = std::stod(f[4]);
      p.status = f[5];
      p.tip_error = std::stod(f[6]);
      p.frequency_error = std::stod(f[7]);
      p.energy_error = std::stod(f[8]);
      p.cost = std::stod(f[9]);
      p.steps = std::stod(f[10]);
      p.pareto = f[11] == "1";
      out.push_back(p);
    } catch (const std::logic_error& e) {  // stoi/stod and the parsers
      throw std::invalid_argument("flexcond::study: line " + std::to_string(n) + ": " + e.what());
    }
  }
  return out;
}

inline std::vector<StudyPoint> read_study_file(const std::string& path) {
  std::ifstream is(path);
  if (!is) throw std::invalid_argument("flexcond::study: cannot open the study CSV '" + path + "'");
  return read_study(is);
}

/// Marks each scene's (cost, error on `o`) Pareto front: the ok points no other ok point of the
/// scene beats in both cost and error (ties in both keep both).
inline void mark_pareto(std::vector<StudyPoint>& pts, Output o = Output::tip_position) {
  for (StudyPoint& p : pts) {
    p.pareto = p.ok();
    for (const StudyPoint& q : pts)
      if (p.pareto && q.ok() && q.scene == p.scene && q.cost <= p.cost && q.error(o) <= p.error(o) &&
          (q.cost < p.cost || q.error(o) < p.error(o)))
        p.pareto = false;
  }
}

/// The cheapest ok point of `scene` whose measured error on `o` is at most `budget`, or none.
inline std::optional<StudyPoint> advise(const std::vector<StudyPoint>& pts, std::string_view scene, Output o,
                                        double budget) {
  std::optional<StudyPoint> best;
  for (const StudyPoint& p : pts)
    if (p.ok() && p.scene == scene && p.error(o) <= budget && (!best || p.cost < best->cost)) best = p;
  return best;
}

}  // namespace flexcond::study

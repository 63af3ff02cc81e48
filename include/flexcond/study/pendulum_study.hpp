#pragma once
// The accuracy-versus-time study (docs/results.md): one pendulum configuration -- chain length,
// reduction method, kept modes, integrator, step -- simulated over a horizon from the seed's
// horizontal release, its tip sampled every 10 ms, its energy and wall time measured. Declared
// here; pendulum_runs.hpp defines the runs, compiled once per chain length (support/study_*.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "flexcond/core/status.hpp"
#include "flexcond/core/types.hpp"
#include "flexcond/reduction/method.hpp"

namespace flexcond::study {

/// real_time: generalized-alpha's fixed-cost scheme (GeneralizedAlpha::real_time(): two Newton
/// iterations and one projection correction a step); real_time_one: the same with one iteration
/// (GeneralizedAlpha::real_time(1), rho_inf 0.7).
enum class Integrator { generalized_alpha, rk4, dopri5, real_time, real_time_one };

inline const char* to_string(Integrator i) {
  switch (i) {
    case Integrator::generalized_alpha: return "GA";
    case Integrator::rk4: return "RK4";
    case Integrator::dopri5: return "DOPRI5";
    case Integrator::real_time: return "GA-RT";
    case Integrator::real_time_one: return "GA-RT1";
  }
  return "?";
}

/// Mode counts the runs are compiled for; full_modes keeps every mode of the 20-element link
/// (21 nodes x 6 DOFs, the 6 of the clamped root node removed): the unreduced FFR model.
inline constexpr int full_modes = 120;
inline constexpr int study_modes[] = {1, 2, 4, 8, 16, 32, full_modes};
inline constexpr double sample_interval = 0.01;  ///< s between tip samples

struct RunConfig {
  reduction::Method method = reduction::Method::enhanced_craig_bampton;
  int modes = 8;
  Integrator integrator = Integrator::generalized_alpha;
  /// Fixed step (GA, GA-RT, RK4; must divide sample_interval) or, for DOPRI5, the relative error
  /// tolerance (absolute tolerance 1e-2 of it).
  double step = 1e-3;
  double horizon = 1.0;  ///< s, a multiple of sample_interval
  int elements = 20;     ///< beam elements per link
  int repeats = 3;       ///< timed repetitions when a run is short (< 0.2 s); the median is kept
};

struct RunResult {
  Status status = Status::ok;
  double failed_at = -1.0;               ///< time of the failed step, or -1
  std::vector<Vector3d> tip;             ///< tip of the last link at t = 0, sample_interval, ...
  std::vector<double> energy;            ///< total energy at the same samples (J)
  double wall = 0.0;                     ///< s of wall time for the horizon (median of repeats)
  double steps = 0.0;                    ///< accepted steps over the horizon
  std::vector<double> frequencies_hz;    ///< the link's reduced eigenfrequencies, root clamped
  bool ok() const noexcept { return status == Status::ok; }
};

inline RunConfig make_config(reduction::Method m, int modes, Integrator integrator, double step, double horizon) {
  RunConfig c;
  c.method = m;
  c.modes = modes;
  c.integrator = integrator;
  c.step = step;
  c.horizon = horizon;
  return c;
}

/// The single flexible pendulum (one link pinned at its root) and the ten-link pendulum.
/// Throw std::invalid_argument for a mode count that is not compiled (study_modes) or a
/// step that does not divide the sample interval.
RunResult run_single_pendulum(const RunConfig& c);
RunResult run_ten_link_pendulum(const RunConfig& c);

/// Largest distance between two tip samplings over their common samples (inf if either failed).
inline double max_tip_distance(const RunResult& a, const RunResult& b) {
  if (!a.ok() || !b.ok()) return std::numeric_limits<double>::infinity();
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.tip.size(), b.tip.size()); ++i) d = std::max(d, (a.tip[i] - b.tip[i]).norm());
  return d;
}

/// max |E(t) - E(0)| over the samples (inf if the run failed).
inline double energy_drift(const RunResult& r) {
  if (!r.ok() || r.energy.empty()) return std::numeric_limits<double>::infinity();
  double d = 0.0;
  for (double e : r.energy) d = std::max(d, std::abs(e - r.energy.front()));
  return d;
}

/// Largest relative error of the first k eigenfrequencies of r's link against those of the full
/// model's; a frequency the reduced link does not have counts as error 1.
inline double frequency_error(const RunResult& r, const RunResult& full, int k = 4) {
  double e = 0.0;
  for (int i = 0; i < k && i < static_cast<int>(full.frequencies_hz.size()); ++i) {
    const double f = full.frequencies_hz[static_cast<std::size_t>(i)];
    e = std::max(e, i < static_cast<int>(r.frequencies_hz.size())
                        ? std::abs(r.frequencies_hz[static_cast<std::size_t>(i)] - f) / f
                        : 1.0);
  }
  return e;
}

}  // namespace flexcond::study

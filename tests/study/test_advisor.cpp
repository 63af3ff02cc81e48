// The mode/step advisor (flexcond/study/advisor.hpp) on the measured study of the last
// scripts/bench.sh run (docs/data/accuracy_vs_time.csv): for three tip budgets on the single
// pendulum, the configuration it picks meets the budget when run here against the study's
// reference, and no cheaper configuration of the study does (those near the budget rerun here).
#include <doctest/doctest.h>

#include <sstream>

#include "flexcond/study/advisor.hpp"

using namespace flexcond;
using namespace flexcond::study;

namespace {
constexpr double kHorizon = 2.0;  // the study's single-pendulum horizon (bench/accuracy_vs_time.cpp)

const std::vector<StudyPoint>& measured() {
  static const std::vector<StudyPoint> pts = read_study_file(FLEXCOND_SOURCE_DIR "/docs/data/accuracy_vs_time.csv");
  return pts;
}

// The study's reference (bench/accuracy_vs_time.cpp): ECB with 32 modes, RK4 at 10 us. The study
// checks it against the unreduced model (all 120 modes), a halved step and a 40-element mesh; the
// differences are below 1e-6 m (docs/results.md), so budgets of 1e-4 m and above are decided by
// the configuration, not by the reference.
const RunResult& reference() {
  static const RunResult r = [] {
    RunConfig c;
    c.method = reduction::Method::enhanced_craig_bampton;
    c.modes = 32;
    c.integrator = Integrator::rk4;
    c.step = 1e-5;
    c.horizon = kHorizon;
    c.repeats = 1;
    return run_single_pendulum(c);
  }();
  return r;
}

double tip_error_when_run(const StudyPoint& p) {
  RunConfig c = p.config(kHorizon);
  c.repeats = 1;
  return max_tip_distance(run_single_pendulum(c), reference());
}
}  // namespace

TEST_CASE("advisor: the pick meets the tip budget when run, and no cheaper point of the study does") {
  REQUIRE(reference().ok());
  // 1e-4 m is met by one mode (the GA time error at 1 ms is 7e-5 m), 1e-5 m needs eight modes and
  // a small step (the study's pick: GA-RT1 at 0.1 ms), 1e-6 m sixteen: three different picks.
  for (const double budget : {1e-4, 1e-5, 1e-6}) {
    CAPTURE(budget);
    const std::optional<StudyPoint> pick = advise(measured(), "single", Output::tip_position, budget);
    REQUIRE(pick.has_value());
    MESSAGE("budget " << budget << " m: " << std::string(reduction::to_string(pick->method)) << " " << pick->modes
                      << " modes " << std::string(to_string(pick->integrator)) << " " << pick->step << ", predicted " << pick->tip_error
                      << " m at " << pick->cost << " s/s");
    const double e = tip_error_when_run(*pick);
    CHECK(e <= budget);
    // The prediction is the measured error: the rerun differs only by the compiler flags
    // (round-off).
    CHECK(e == doctest::Approx(pick->tip_error).epsilon(0.01));
    // Every cheaper configuration misses the budget in the study; those within 10x of it (where a
    // rerun could tip the balance) are rerun here and must miss it again.
    int cheaper = 0, rerun = 0;
    for (const StudyPoint& p : measured()) {
      if (p.scene != "single" || !p.ok() || p.cost >= pick->cost) continue;
      ++cheaper;
      CAPTURE(p.modes);
      CAPTURE(p.step);
      CHECK(p.tip_error > budget);
      if (p.tip_error < 10.0 * budget) {
        ++rerun;
        CHECK(tip_error_when_run(p) > budget);
      }
    }
    MESSAGE(cheaper << " cheaper configurations miss it, " << rerun << " of them rerun");
    // Each budget has cheaper configurations to reject, so the check above is not empty.
    CHECK(cheaper > 0);
  }
}

TEST_CASE("advisor: a frequency budget picks the fewest modes whose first four frequencies meet it") {
  const std::optional<StudyPoint> pick = advise(measured(), "single", Output::frequency, 1e-3);
  REQUIRE(pick.has_value());
  RunConfig c = pick->config(sample_interval);
  c.repeats = 1;
  const RunResult r = run_single_pendulum(c);
  RunConfig f = c;
  f.method = reduction::Method::normal_modes;
  f.modes = full_modes;
  f.integrator = Integrator::generalized_alpha;  // the all-mode model runs with GA only
  f.step = 5e-5;
  CHECK(frequency_error(r, run_single_pendulum(f)) <= 1e-3);
  for (const StudyPoint& p : measured())
    if (p.scene == "single" && p.ok() && p.cost < pick->cost) CHECK(p.frequency_error > 1e-3);
}

TEST_CASE("advisor: a budget nothing meets gives no pick; the Pareto front is non-dominated") {
  CHECK_FALSE(advise(measured(), "single", Output::tip_position, 1e-15).has_value());
  CHECK_FALSE(advise(measured(), "no_such_scene", Output::tip_position, 1.0).has_value());
  std::vector<StudyPoint> pts = measured();
  mark_pareto(pts);
  int front = 0;
  for (const StudyPoint& p : pts) {
    if (!p.pareto) continue;
    ++front;
    for (const StudyPoint& q : pts)
      if (q.ok() && q.scene == p.scene) CHECK_FALSE((q.cost < p.cost && q.tip_error < p.tip_error));
  }
  CHECK(front >= 3);
  // The stored flags (marked on the unrounded values) are non-dominated in the stored, rounded ones
  // too, and every point mark_pareto finds here that is not stored as such ties a stored front point
  // in cost or in error after the rounding to 6 digits (a tie in one value changes dominance).
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const StudyPoint& p = measured()[i];
    if (p.pareto)
      for (const StudyPoint& q : measured())
        if (q.ok() && q.scene == p.scene) CHECK_FALSE((q.cost < p.cost && q.tip_error < p.tip_error));
    if (pts[i].pareto && !p.pareto) {
      bool tie = false;
      for (const StudyPoint& q : measured())
        tie = tie || (q.pareto && q.scene == p.scene && (q.cost == p.cost || q.tip_error == p.tip_error));
      CHECK(tie);
    }
  }
}

TEST_CASE("advisor: the study CSV is checked line by line") {
  std::istringstream wrong_header("scene,method\n");
  CHECK_THROWS_WITH_AS(read_study(wrong_header), doctest::Contains("not a study CSV"), std::invalid_argument);
  std::istringstream short_line(std::string(study_header) + "\nsingle,ECB,8\n");
  CHECK_THROWS_WITH_AS(read_study(short_line), doctest::Contains("line 2 has 3 fields"), std::invalid_argument);
  std::istringstream bad_method(std::string(study_header) + "\nsingle,XYZ,8,GA,0.001,ok,1,1,1,1,1,0\n");
  CHECK_THROWS_WITH_AS(read_study(bad_method), doctest::Contains("unknown reduction method 'XYZ'"), std::invalid_argument);
  // Written and read back, a point is unchanged (6 significant digits).
  const auto round_trip = [](const StudyPoint& p) {
    std::ostringstream os;
    os << study_header << '\n';
    write_point(os, p);
    std::istringstream is(os.str());
    return read_study(is);
  };
  StudyPoint p;
  p.scene = "single";
  p.modes = 4;
  p.integrator = Integrator::rk4;
  p.step = 5e-5;
  p.tip_error = 1.25e-4;
  p.cost = 0.0123;
  const std::vector<StudyPoint> back = round_trip(p);
  REQUIRE(back.size() == 1);
  CHECK(back[0].integrator == Integrator::rk4);
  CHECK(back[0].step == 5e-5);
  CHECK(back[0].tip_error == 1.25e-4);
  // Every integrator's label reads back as that integrator.
  for (const Integrator i : {Integrator::generalized_alpha, Integrator::rk4, Integrator::dopri5, Integrator::real_time,
                             Integrator::real_time_one}) {
    p.integrator = i;
    const std::vector<StudyPoint> again = round_trip(p);
    REQUIRE(again.size() == 1);
    CHECK(again[0].integrator == i);
  }
}

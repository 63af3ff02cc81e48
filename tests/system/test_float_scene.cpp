// A float scene through the whole step: the ten-link pendulum (default link, 8 modes) cast from
// the double set-up wing, run 0.2 s with RK4 and with generalized-alpha (and 0.05 s with adaptive
// Dormand-Prince), against the same runs in double; the three solvers at one state. Every run-time type is float (checked at compile time); the accuracy of float as such
// is not the subject here, only that the scalar flows through and the result is float-close.
#include <doctest/doctest.h>

#include <algorithm>
#include <numbers>
#include <string>
#include <type_traits>

#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "support/pendulum_tip.hpp"
#include "support/runs.hpp"

using namespace flexcond;

namespace {

// Bounds on |tip(float) - tip(double)| after 0.2 s. Measured: 5.3e-7 m (RK4, h = 2e-4) and
// 8.2e-7 m (generalized-alpha, h = 1e-3), i.e. below one float ulp of the tip's x ~ 10 m
// (2^-20 = 9.5e-7 m): what is left is the rounding of the positions and the float projection
// tolerance (3.8e-6 m on |c|). The bounds are about five times the measured values (2.6 and 4.1
// float ulps at 10 m), so a float path that lost precision somewhere (a double constant rounded
// twice, a tolerance never met) fails while rounding noise does not.
constexpr double rk4_bound = 2.5e-6, ga_bound = 4e-6;

using FloatChain = scenes::PendulumChain<10, 8, float>;
using DoubleChain = scenes::PendulumChain<10, 8>;

static_assert(std::is_same_v<FloatChain::Scalar, float> && std::is_same_v<DoubleChain::Scalar, double>);
static_assert(std::is_same_v<system::State<FloatChain>::PositionVector::Scalar, float>);
static_assert(std::is_same_v<decltype(system::State<FloatChain>::t), float>);
static_assert(std::is_same_v<system::SceneData<FloatChain>::ConstraintVector::Scalar, float>);
using FloatData = system::SceneData<FloatChain>;
static_assert(std::is_same_v<decltype(boost::hana::at_c<8>(std::declval<FloatData>().joints).Jy_i)::Scalar, float>);
static_assert(std::is_same_v<decltype(boost::hana::at_c<9>(std::declval<FloatData>().bodies).M_yy)::Scalar, float>);
static_assert(std::is_same_v<integrators::DefaultSolver<FloatChain>::Scalar, float>);
static_assert(std::is_same_v<solvers::CondensedDense<FloatChain>::Scalar, float>);
static_assert(std::is_same_v<solvers::Conventional<FloatChain>::Scalar, float>);
static_assert(std::is_same_v<integrators::RK4<FloatChain>::Report, integrators::BasicStepReport<float>>);
static_assert(std::is_same_v<integrators::GeneralizedAlpha<FloatChain>::Report, integrators::BasicStepReport<float>>);

struct Run {
  Vector3d tip;
  int failed = 0;            ///< steps that did not return ok
  double max_violation = 0;  ///< largest |c| after a step's projection
  int iterations = 0;        ///< Newton iterations in all (implicit)
  int evaluations = 0;       ///< full evaluations in all
};

template <class Integrator, class SceneT>
Run run(const SceneT& scene, typename SceneT::Scalar h, int steps) {
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = scenes::chain_initial_state(scene);
  Integrator integrator(scene);
  Run out;
  for (int i = 0; i < steps; ++i) {
    const typename Integrator::Report rep = integrator.step(scene, data, s, h);
    if (rep.status != Status::ok) ++out.failed;
    out.max_violation = std::max(out.max_violation, static_cast<double>(rep.constraint_violation));
    out.iterations += rep.iterations;
    out.evaluations += rep.evaluations;
  }
  out.tip = test::tip_position(scene, s);  // computed in the scene's scalar, returned in double
  return out;
}

void compare(const std::string& name, const Run& d, const Run& f, double bound) {
  CHECK(d.failed == 0);
  CHECK(f.failed == 0);
  const double diff = (f.tip - d.tip).norm();
  MESSAGE(name << ": tip (double) " << d.tip.transpose() << ", |float - double| = " << diff << " m; max |c| "
               << d.max_violation << " (double), " << f.max_violation << " (float); Newton iterations "
               << d.iterations << " (double), " << f.iterations << " (float); evaluations " << d.evaluations
               << " (double), " << f.evaluations << " (float)");
  CHECK(diff < bound);
}

}  // namespace

TEST_CASE("float scene: ten-link pendulum, 0.2 s with RK4 and generalized-alpha, close to double") {
  const body::FlexibleBodyModel<8> link = scenes::default_link<8>();
  const DoubleChain sd = scenes::make_pendulum_chain<10, 8>(link);
  const FloatChain sf = scenes::make_pendulum_chain<10, 8, float>(link);

  compare("RK4", run<integrators::RK4<DoubleChain>>(sd, 2e-4, 1000), run<integrators::RK4<FloatChain>>(sf, 2e-4f, 1000),
          rk4_bound);
  compare("GA", run<integrators::GeneralizedAlpha<DoubleChain>>(sd, 1e-3, 200),
          run<integrators::GeneralizedAlpha<FloatChain>>(sf, 1e-3f, 200), ga_bound);
}

TEST_CASE("float scene: the three solvers give the double accelerations at a moving state") {
  const body::FlexibleBodyModel<8> link = scenes::default_link<8>();
  const DoubleChain sd = scenes::make_pendulum_chain<10, 8>(link);
  const FloatChain sf = scenes::make_pendulum_chain<10, 8, float>(link);
  // A moving, deformed state: the double RK4 run of 0.05 s, rounded to float.
  system::SceneData<DoubleChain> dd(sd);
  system::State<DoubleChain> s = scenes::chain_initial_state(sd);
  integrators::RK4<DoubleChain> rk4(sd);
  for (int i = 0; i < 250; ++i) REQUIRE(rk4.step(sd, dd, s, 2e-4).status == Status::ok);
  REQUIRE(system::evaluate(sd, dd, s.q, s.v) == Status::ok);
  REQUIRE(solvers::solve(sd, dd, solvers::Solver::condensed_structured) == Status::ok);
  system::SceneData<FloatChain> df(sf);
  const system::State<FloatChain>::PositionVector qf = s.q.cast<float>();
  const system::State<FloatChain>::VelocityVector vf = s.v.cast<float>();
  for (const solvers::Solver sv :
       {solvers::Solver::conventional, solvers::Solver::condensed_dense, solvers::Solver::condensed_structured}) {
    REQUIRE(system::evaluate(sf, df, qf, vf) == Status::ok);
    REQUIRE(solvers::solve(sf, df, sv) == Status::ok);
    const double rel = (df.v_dot.cast<double>() - dd.v_dot).norm() / dd.v_dot.norm();
    MESSAGE(std::string(solvers::to_string(sv)) << ": |a(float) - a(double)| / |a| = " << rel);
    // Measured 1.5e-4 (conventional), 2.2e-4 (condensed dense), 2.3e-4 (condensed structured):
    // the float state itself is rounded, and the stiff modal rows amplify it. Bound ~5x that.
    CHECK(rel < 1e-3);
  }
}

struct AdaptiveRun {
  Vector3d tip;
  int failed = 0, steps = 0, rejected = 0;
};

/// Adaptive Dormand-Prince with its default options up to t_end.
template <class SceneT>
AdaptiveRun run_dopri5(const SceneT& scene, typename SceneT::Scalar t_end) {
  using S = typename SceneT::Scalar;
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = scenes::chain_initial_state(scene);
  integrators::DormandPrince45<SceneT> dp(scene);
  AdaptiveRun out;
  S h = S(1e-5);
  const test::AdaptiveRun r = test::dopri_run_to(scene, data, dp, s, t_end, h);
  out.failed = r.status == Status::ok ? 0 : 1;
  out.rejected = static_cast<int>(r.rejected);
  out.steps = static_cast<int>(r.steps);
  out.tip = test::tip_position(scene, s);  // computed in the scene's scalar, returned in double
  return out;
}

TEST_CASE("float scene: adaptive Dormand-Prince with the float default tolerances, 0.05 s") {
  const body::FlexibleBodyModel<8> link = scenes::default_link<8>();
  const AdaptiveRun d = run_dopri5(scenes::make_pendulum_chain<10, 8>(link), 0.05);
  const AdaptiveRun f = run_dopri5(scenes::make_pendulum_chain<10, 8, float>(link), 0.05f);
  CHECK(d.failed == 0);
  CHECK(f.failed == 0);
  const double diff = (f.tip - d.tip).norm();
  MESSAGE("DOPRI5: steps " << d.steps << " (double), " << f.steps << " (float); rejected " << d.rejected << ", "
                           << f.rejected << "; |tip(float) - tip(double)| = " << diff << " m");
  // Measured 2.5e-5 m (328 float steps, 16 rejected; 2428 double steps): the float defaults
  // rtol = atol = 1.2e-5 make a coarser run than double's 1e-8 / 1e-10, and its error is of that
  // order. Bound 4x the measurement.
  CHECK(diff < 1e-4);
}

TEST_CASE("float scene: generalized-alpha runs the ten-link pendulum 10 s at 1 ms, within 2.5e-4 m of double") {
  // Released 30 deg below the horizontal (no whip: double needs no substeps either). The cause
  // of float's failures was Newton's tolerance below float's noise: corrections of 7e-5 to 3e-4
  // of max |x_dd| oscillating in sign, so a step never met atol 1e-4 and failed after its
  // substeps. Options::newton_noise (1000 float epsilons of max |x_dd|) widens the bound to that
  // floor; with it 0 the same run still fails (measured at t = 0.298 s).
  const body::FlexibleBodyModel<8> link = scenes::default_link<8>();
  const DoubleChain sd = scenes::make_pendulum_chain<10, 8>(link);
  const FloatChain sf = scenes::make_pendulum_chain<10, 8, float>(link);
  const double angle = -std::numbers::pi / 6;
  struct PairRun {
    int failed = 0;          ///< the float step that failed (0: none)
    double max_gap = 0.0;    ///< largest |tip(float) - tip(double)| over the run (m)
    long iterations = 0;     ///< float Newton iterations in all
    int substepped = 0;      ///< float steps that needed substeps
  };
  const auto run_pair = [&](const typename integrators::GeneralizedAlpha<FloatChain>::Options& opt) {
    system::SceneData<DoubleChain> dd(sd);
    system::SceneData<FloatChain> df(sf);
    system::State<DoubleChain> xd = scenes::chain_initial_state(sd, 1.0, angle);
    system::State<FloatChain> xf = scenes::chain_initial_state(sf, 1.0f, static_cast<float>(angle));
    integrators::GeneralizedAlpha<DoubleChain> gd(sd);
    integrators::GeneralizedAlpha<FloatChain> gf(sf, opt);
    PairRun out;
    for (int i = 0; i < 10000; ++i) {
      REQUIRE(gd.step(sd, dd, xd, 1e-3).status == Status::ok);
      const integrators::BasicStepReport<float> rep = gf.step(sf, df, xf, 1e-3f);
      if (rep.status != Status::ok) {
        out.failed = i + 1;
        break;
      }
      out.substepped += rep.substeps > 1;
      out.iterations += rep.iterations;
      out.max_gap = std::max(out.max_gap, (test::tip_position(sf, xf) - test::tip_position(sd, xd)).norm());
    }
    return out;
  };
  const PairRun with_floor = run_pair({});
  MESSAGE("float GA 10 s from -30 deg: failed at step " << with_floor.failed << " (0: none), max |tip(float) - tip(double)| "
                                                       << with_floor.max_gap << " m, " << with_floor.iterations / 1e4
                                                       << " iterations a step, steps with substeps " << with_floor.substepped);
  CHECK(with_floor.failed == 0);
  CHECK(with_floor.substepped == 0);
  // Measured 4.9e-5 m over the 10 s at 2.37 iterations a step (four float ulps of 10 m are
  // 3.8e-6 m: what grows is the trajectory's own sensitivity to the rounding, the swing's phase).
  // Bound about 5x.
  CHECK(with_floor.max_gap < 2.5e-4);
  // The real-time scheme in float (fixed iterations, one projection correction: no tolerance for
  // float's noise to meet), against double's converged run. Three iterations must run the 10 s
  // within the same bound. Two, which carry double, are not enough in float: measured, the step
  // at t = 4.187 s leaves 1.1e-3 m that one projection correction cannot remove (not_converged,
  // the state untouched); with the iterated projection, or three iterations, the run completes.
  const PairRun three = run_pair(integrators::GeneralizedAlpha<FloatChain>::real_time(3));
  const PairRun two = run_pair(integrators::GeneralizedAlpha<FloatChain>::real_time(2));
  MESSAGE("float real-time scheme 10 s from -30 deg: 3 iterations failed at step " << three.failed << " (0: none), max |tip(float) - "
                                                                      << "tip(double)| " << three.max_gap << " m; 2 iterations failed at step "
                                                                      << two.failed);
  CHECK(three.failed == 0);
  // Measured 1.7e-4 m, against the converged float run's 6e-5 m: the fixed iterations' remainder
  // (float corrections of up to 1e3 tolerances) adds to the rounding's phase drift. Bound 3x.
  CHECK(three.max_gap < 5e-4);
  WARN(two.failed > 0);  // the documented limit
  // One iteration (real_time(1), rho_inf 0.7) stops sooner: measured at t = 1.605 s.
  const PairRun one = run_pair(integrators::GeneralizedAlpha<FloatChain>::real_time(1));
  MESSAGE("float real_time(1) 10 s from -30 deg: failed at step " << one.failed << " (0: none)");
  WARN(one.failed > 0);  // the documented limit
  // Two iterations with the matrix refactored at every iterate (one factorisation more a step) carry
  // the 10 s, but measured 4.9e-3 m off double's run at the worst, against 1.7e-4 m with three frozen
  // iterations: in float the scheme wants three. Bound 1e-2 m (2x): a guard that the run completes and
  // stays on the trajectory, not an accuracy claim.
  const PairRun two_refactored = run_pair(
      integrators::GeneralizedAlpha<FloatChain>::real_time(2, integrators::NewtonMatrix::per_iteration));
  MESSAGE("float real_time(2, per_iteration) 10 s from -30 deg: failed at step " << two_refactored.failed
                                                                               << " (0: none), max |tip(float) - tip(double)| "
                                                                               << two_refactored.max_gap << " m");
  CHECK(two_refactored.failed == 0);
  CHECK(two_refactored.max_gap < 1e-2);
  typename integrators::GeneralizedAlpha<FloatChain>::Options no_floor;
  no_floor.newton_noise = 0.0f;
  const PairRun without = run_pair(no_floor);
  MESSAGE("the same with newton_noise = 0: failed at step " << without.failed);
  CHECK(without.failed > 0);
}

// Hard cases for the integrators (issue "[3/7] integration and stability", partial): the
// conservative ten-link chain over 10 s, a chain released from its singular straight-down
// position, extreme mode counts, and non-finite input.
#include <doctest/doctest.h>

#include <cfloat>
#include <limits>

#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/assembly.hpp"
#include "flexcond/system/energy.hpp"
#include "support/check_untouched.hpp"
#include "support/energy.hpp"
#include "support/runs.hpp"
#include "support/solver_list.hpp"
#include "support/negative_mass.hpp"

using namespace flexcond;


TEST_CASE("hard case 1: conservative ten-link chain, 10 s, adaptive Dormand-Prince at tight tolerance" *
          doctest::test_suite("long")) {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  typename integrators::DormandPrince45<SceneT>::Options opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  integrators::DormandPrince45<SceneT> dp(scene, opt);
  const double e0 = test::total_energy(scene, data, s);
  double h = 1e-5, drift = 0.0, kin_max = 0.0;
  long steps = 0;
  const test::AdaptiveRun run = test::dopri_run_to(scene, data, dp, s, 10.0, h, [&](const auto&, const auto& x) {
    if (++steps % 100 != 0) return;
    double kin = 0.0;
    drift = std::max(drift, std::abs(test::total_energy(scene, data, x, &kin) - e0));
    kin_max = std::max(kin_max, kin);
  });
  REQUIRE(run.status == Status::ok);
  const long rejected = run.rejected;
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  const double violation = data.value.cwiseAbs().maxCoeff();
  MESSAGE("DOPRI5 10 s: " << steps << " steps, " << rejected << " rejected, energy drift / peak T = "
                          << drift / kin_max << ", constraint violation (no projection) " << violation << " m");
  // E(0) = 0 (released at rest, V = 0): drift relative to the energy exchanged (peak kinetic).
  CHECK(drift / kin_max <= 1e-6);
}

TEST_CASE("hard case 1b: RK4 with projection keeps the constraint violation below 1e-9 m over 10 s" *
          doctest::test_suite("long")) {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  integrators::RK4<SceneT> rk4(scene);
  double worst = 0.0;
  const test::EnergyDrift e = test::energy_drift(scene, s, 50000, 500, [&](system::State<SceneT>& x) {
    const integrators::StepReport rep = rk4.step(scene, data, x, 2e-4);
    worst = std::max(worst, rep.constraint_violation);
    return rep.status;
  });
  const double gain = e.max_gain, loss = e.max_loss, kin_max = e.kin_max;
  MESSAGE("RK4 h = 2e-4 + projection, 10 s: max violation " << worst << " m; energy gain / peak T " << gain / kin_max
                                                             << ", loss / peak T " << loss / kin_max);
  CHECK(worst <= 1e-9);
  // RK4 damps the fast modes near h omega ~ 1 and the projection removes constraint-violating
  // energy: energy may leave the system (measured and reported) but must never be created.
  CHECK(gain / kin_max <= 1e-6);
}

TEST_CASE("hard case 3: chain hanging straight down (singular configuration), tiny perturbation") {
  constexpr int NM = 4;
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  const auto scene = scenes::make_pendulum_chain<10, NM>(link);
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = system::initial_state(scene);
  const Eigen::Quaterniond down(Eigen::AngleAxisd(-M_PI / 2, Vector3d::UnitZ()));
  for (int b = 0; b < 10; ++b) {
    s.q.segment<3>(SceneT::q_offset(b)) = Vector3d(0.0, -b, 0.0);
    s.q.segment<4>(SceneT::q_offset(b) + 3) << down.w(), down.x(), down.y(), down.z();
  }
  const double w = 1e-6;  // last link nudged about its pin
  s.v[SceneT::v_offset(9) + 5] = w;
  // The nudge is all the energy there is to trade: T0 = 1/2 J_zz w^2 (undeformed, pin at the
  // frame origin), ~5e-13 J against |E0| ~ 1.5e3 J of gravity potential.
  double t0 = 0.0;
  const double e0 = test::total_energy(scene, data, s, &t0);
  CHECK(t0 == doctest::Approx(0.5 * link.J0(2, 2) * w * w).epsilon(1e-12));
  // Angle of link 9 from straight down, from its frame's x axis.
  auto swing = [](const system::State<SceneT>& x) {
    const Vector3d ex = x.rotation(9).toRotationMatrix().col(0);
    return std::atan2(ex.y(), ex.x()) + M_PI / 2;
  };
  integrators::RK4<SceneT> rk4(scene);
  double t_min = t0, t_max = 0.0, angle_max = 0.0;
  const test::EnergyDrift e = test::energy_drift(
      scene, s, 5000, 1, [&](system::State<SceneT>& x) { return rk4.step(scene, data, x, 2e-4); },
      [&](double, double kin, const system::State<SceneT>& x) {
        t_min = std::min(t_min, kin);
        t_max = std::max(t_max, kin);
        angle_max = std::max(angle_max, std::abs(swing(x)));
      });
  CHECK(s.q.allFinite());
  // Alone on a fixed pin link 9 would swing to w / Omega, Omega = sqrt(m g d / I_O).
  const double omega = std::sqrt(9.81 * link.first_moment.norm() / link.J0(2, 2));
  MESSAGE("hanging chain, nudge " << w << " rad/s (T0 = " << t0 << " J), 1 s of RK4: min T / T0 " << t_min / t0 << ", max T / T0 - 1 "
                                  << t_max / t0 - 1.0 << ", link 9 swings to " << angle_max << " rad (w / Omega = " << w / omega
                                  << "); |E - E0| = " << e.drift() << " J = " << e.drift() / (DBL_EPSILON * std::abs(e0))
                                  << " eps |E0|");
  // Hanging at rest is the energy minimum (V - V0 >= 0, strain >= 0), so T <= T0 all along: a
  // step creating energy at the nudge's scale shows here. T is 1/2 v^T M v of velocities ~1e-6,
  // resolved to ~1e-15 relative (no cancellation, unlike E); RK4's energy error at h Omega = 8e-4
  // is ~(h Omega)^4 = 4e-13 relative. Measured: max T after the first step is 5.9e-7 below T0 (the
  // swing starts trading at once); allowed: 1e-9 above it.
  CHECK(t_max <= (1.0 + 1e-9) * t0);
  // ... and the nudge did move the chain: its kinetic energy went into the swing (T dips to 0.375
  // T0 within the second, measured) and link 9 swung out to 0.69 w / Omega (measured; the pin moves
  // with link 8, so not the fixed-pin amplitude exactly). A step that does nothing gives 1 and 0.
  CHECK(t_min <= 0.5 * t0);
  CHECK(angle_max >= 0.5 * w / omega);
  // The total energy is resolved only to ~eps |E0| = 3.4e-13 J, the nudge's own size: bounded by
  // the round-off of its ten same-signed potential terms (10 eps |E0|) plus the nudge energy that
  // may sit in V (1.5 eps |E0|); measured 0.67 eps |E0| (one ulp).
  CHECK(e.drift() <= 12 * DBL_EPSILON * std::abs(e0));
}

TEST_CASE("hard case 7 (partial): NM = 1 and NM = 16 chains compile and run on every solver") {
  const auto s1 = scenes::make_pendulum_chain<2, 1>(scenes::make_link<1>({}));
  const auto s16 = scenes::make_pendulum_chain<3, 16>(scenes::make_link<16>({}));
  auto run = [](const auto& scene, double h) {
    using SceneT = std::decay_t<decltype(scene)>;
    test::for_each_solver<SceneT>([&](auto tag) {
      system::SceneData<SceneT> data(scene);
      system::State s = scenes::chain_initial_state(scene);
      integrators::RK4<SceneT, typename decltype(tag)::type> rk4(scene);
      for (int i = 0; i < 200; ++i) REQUIRE(rk4.step(scene, data, s, h).status == Status::ok);
      CHECK(s.q.allFinite());
    });
  };
  run(s1, 1e-4);
  run(s16, 2e-5);  // 16 modes reach ~1e5 rad/s: RK4 needs h omega < 2.8
}

TEST_CASE("hard case 8: non-finite input state or a negative step returns a status and leaves the state untouched") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<3, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  for (int where = 0; where < 2; ++where) {
    system::State s = scenes::chain_initial_state(scene);
    (where == 0 ? s.q[9] : s.v[7]) = where == 0 ? std::numeric_limits<double>::quiet_NaN()
                                                : std::numeric_limits<double>::infinity();
    const system::State before = s;
    integrators::RK4<SceneT> rk4(scene);
    integrators::DormandPrince45<SceneT> dp(scene);
    CHECK(rk4.step(scene, data, s, 1e-4).status == Status::non_finite);
    CHECK(dp.step(scene, data, s, 1e-4).status == Status::non_finite);
    test::check_untouched(before, s);  // bitwise: the NaN / inf entries too
    CHECK(rk4.step(scene, data, s, -1.0).status == Status::invalid_step);  // a bad step is refused first
    test::check_untouched(before, s);
  }
}

namespace {
/// A chain whose links all vibrate (every modal velocity 0.1): modes up to ~1e3 rad/s that no step
/// near 1e-2 s follows.
template <class SceneT>
system::State<SceneT> vibrating(const SceneT& scene) {
  system::State<SceneT> s = scenes::chain_initial_state(scene);
  for (int b = 0; b < SceneT::num_bodies; ++b)
    for (int j = 0; j < SceneT::nm[b]; ++j) s.v[SceneT::v_offset(b) + 6 + j] = 0.1;
  // The bodies' rigid rates take up what the modal rates do at the joints (the modal rates stay).
  REQUIRE(system::assemble(scene, s).status == Status::ok);
  return s;
}

/// After a failed step: the integrator that failed and a fresh one with the same options take the
/// same step from the same state, bit for bit (nothing of the failure is carried over).
template <class SceneT, class Integrator>
void check_usable(const SceneT& scene, Integrator& used, Integrator fresh, const system::State<SceneT>& from, double h) {
  system::SceneData<SceneT> d1(scene), d2(scene);
  system::State<SceneT> a = from, b = from;
  const auto ra = used.step(scene, d1, a, h);
  const auto rb = fresh.step(scene, d2, b, h);
  CHECK(ra.status == Status::ok);
  CHECK(rb.status == Status::ok);
  CHECK(a.t > from.t);
  CHECK(test::untouched(b, a));
}
}  // namespace

TEST_CASE("Dormand-Prince status contract: step_too_small, not_converged, a failed projection; state untouched") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<3, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  using DP = integrators::DormandPrince45<SceneT>;
  system::SceneData<SceneT> data(scene);
  const system::State<SceneT> released = scenes::chain_initial_state(scene), shaking = vibrating(scene);
  {
    // h_min = 1e-3: there h omega_max ~ 1, the error estimate of the vibrating modes is far above
    // the default tolerance, so every trial is rejected until h < h_min.
    typename DP::Options opt;
    opt.h_min = 1e-3;
    DP dp(scene, opt);
    system::State<SceneT> s = shaking;
    const typename DP::Report rep = dp.step(scene, data, s, 1e-2);
    MESSAGE("h_min = 1e-3: " << to_string(rep.status) << " after " << rep.rejected << " rejected trials");
    CHECK(rep.status == Status::step_too_small);
    CHECK(rep.rejected >= 1);  // it got there by rejections, not by the input check
    test::check_untouched(shaking, s);
    // Usable: the hanging chain at rest (an equilibrium) is accepted at h_min.
    system::State<SceneT> hanging = scenes::chain_initial_state(scene, 1.0, -M_PI / 2);
    check_usable(scene, dp, DP(scene, opt), hanging, 1e-3);
  }
  {
    // No rejection allowed: the first trial's error is above tolerance.
    typename DP::Options opt;
    opt.max_rejections = 0;
    DP dp(scene, opt);
    system::State<SceneT> s = shaking;
    // At 1e-3 (h omega_max ~ 1: stable, so the trial stays finite and the status is the
    // controller's, not non_finite).
    const typename DP::Report rep = dp.step(scene, data, s, 1e-3);
    CHECK(rep.status == Status::not_converged);
    CHECK(rep.rejected == 1);
    test::check_untouched(shaking, s);
    check_usable(scene, dp, DP(scene, opt), released, 1e-6);  // h^5 far below tolerance: accepted at once
  }
  {
    // Projection after the step with one Gauss-Newton iteration, from 0.1 m off the manifold:
    // Gauss-Newton converges quadratically, one iteration leaves ~1e-2 of it, far above
    // max_violation = 1e-8.
    typename DP::Options opt;
    opt.project = true;
    opt.projection.max_iterations = 1;
    system::State<SceneT> off = released;
    off.position(2).y() += 0.1;
    system::State<SceneT> s = off;
    {
      // By default the step refuses a state that far off its joints, untouched, naming the gap.
      DP checked(scene, opt);
      const typename DP::Report refused = checked.step(scene, data, s, 1e-5);
      CHECK(refused.status == Status::not_assembled);
      CHECK(refused.constraint_violation == doctest::Approx(0.1).epsilon(1e-6));
      test::check_untouched(off, s);
    }
    opt.assembly.enabled = false;  // what the projection does with it
    DP dp(scene, opt);
    const typename DP::Report rep = dp.step(scene, data, s, 1e-5);
    CHECK(rep.status == Status::not_converged);
    test::check_untouched(off, s);
    // From the consistent release the drift after one step is within the tolerance.
    check_usable(scene, dp, DP(scene, opt), released, 1e-5);
  }
}

namespace {
/// One RK4 and one Dormand-Prince step on a scene whose system is singular: both report
/// singular_matrix, Dormand-Prince without retrying (a smaller step cannot cure it), and the state
/// stays bitwise what it was.
template <class SceneT, class RK, class DP>
void check_refused_singular(const SceneT& scene, system::SceneData<SceneT>& data, const system::State<SceneT>& s0, RK& rk4,
                            DP& dp) {
  system::State<SceneT> s = s0;
  CHECK(rk4.step(scene, data, s, 1e-4).status == Status::singular_matrix);
  test::check_untouched(s0, s);
  const auto rep = dp.step(scene, data, s, 1e-4);
  CHECK(rep.status == Status::singular_matrix);
  CHECK(rep.rejected == 0);
  test::check_untouched(s0, s);
}
}  // namespace

TEST_CASE("singular_matrix through the explicit integrators: dependent joints, a mass that is not positive") {
  // (a) A rigid link pinned twice at the same point by the same revolute: the second joint's five
  // rows repeat the first's, the Schur complement is singular at every configuration.
  namespace hana = boost::hana;
  const auto twice = system::make_scene(hana::make_tuple(scenes::make_link<0>({})),
                                        hana::make_tuple(joints::Revolute<joints::ground, 0>{0, 0, {}},
                                                         joints::Revolute<joints::ground, 0>{0, 0, {}}),
                                        hana::make_tuple(effects::Gravity{}));
  using Twice = std::decay_t<decltype(twice)>;
  {
    system::SceneData<Twice> data(twice);
    integrators::RK4<Twice> rk4(twice);
    integrators::DormandPrince45<Twice> dp(twice);
    check_refused_singular(twice, data, scenes::chain_initial_state(twice), rk4, dp);
  }
  // (b) The three-link chain with link 1's mass made negative (M_rr = -m I): the body's
  // condensation fails; with the mass restored the same integrator objects step as fresh ones.
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<3, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const auto bad = test::with_negative_mass<1>(scene);
  system::SceneData<SceneT> data(scene);
  const system::State<SceneT> s0 = scenes::chain_initial_state(scene);
  integrators::RK4<SceneT> rk4(scene);
  integrators::DormandPrince45<SceneT> dp(scene);
  check_refused_singular(bad, data, s0, rk4, dp);
  check_usable(scene, rk4, integrators::RK4<SceneT>(scene), s0, 1e-4);
  check_usable(scene, dp, integrators::DormandPrince45<SceneT>(scene), s0, 1e-5);
}

TEST_CASE("drift control: Baumgarte keeps the violation of an unprojected RK4 run bounded and small") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  auto worst_violation = [&](stabilization::Baumgarte bg) {
    system::SceneData<SceneT> data(scene);
    system::State s = scenes::chain_initial_state(scene);
    typename integrators::RK4<SceneT>::Options opt;
    opt.project = false;
    opt.baumgarte = bg;
    integrators::RK4<SceneT> rk4(scene, opt);
    double worst = 0.0;
    for (int i = 0; i < 10000; ++i) {
      REQUIRE(rk4.step(scene, data, s, 2e-4).status == Status::ok);
      if (i % 100 == 99) {
        REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
        worst = std::max(worst, data.value.cwiseAbs().maxCoeff());
      }
    }
    return worst;
  };
  const double plain = worst_violation({}), stabilised = worst_violation({20.0, 20.0});
  MESSAGE("RK4 h = 2e-4, 2 s, no projection: max violation " << plain << " m plain, " << stabilised
                                                             << " m with Baumgarte alpha = beta = 20/s");
  CHECK(stabilised < 0.1 * plain);
  CHECK(stabilised < 1e-8);
}

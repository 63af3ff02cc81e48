// Hard cases for the implicit generalized-alpha integrator at the real-time step of 1 ms:
// long conservative runs (energy), a stiff chain (E x 1000, modes far above 5 kHz) against a
// small-step explicit reference, the explicit method refusing a step beyond its stability
// limit, extreme mass and stiffness ratios, and a 1e6-step run.
#include <doctest/doctest.h>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/energy.hpp"
#include "support/check_untouched.hpp"
#include "support/energy.hpp"
#include "support/runs.hpp"
#include "support/solver_agreement.hpp"

using namespace flexcond;
namespace hana = boost::hana;

namespace {

/// Undeformed tip of body b's frame: the rigid-body part of its motion.
template <class SceneT>
Vector3d frame_tip(const system::State<SceneT>& s, int b, double length = 1.0) {
  const int o = SceneT::q_offset(b);
  return s.q.template segment<3>(o) + body::rotation_from_quaternion(s.q.template segment<4>(o + 3)) * Vector3d(length, 0.0, 0.0);
}

struct EnergyRun {
  double drift_first = 0.0, drift_second = 0.0, kin_max = 0.0, violation = 0.0, mean_iterations = 0.0;
  double omega_max = 0.0;  ///< largest body angular speed seen (rad/s)
  int max_iterations = 0;
  long steps = 0;
};

/// Runs generalized-alpha at step h to t_end; energy sampled every `every` steps.
template <class SceneT>
EnergyRun run_energy(const SceneT& scene, system::State<SceneT> s, double h, double t_end, double rho, int every = 10,
                     stabilization::ProjectionMasses masses = stabilization::ProjectionMasses::held_once) {
  system::SceneData<SceneT> data(scene);
  typename integrators::GeneralizedAlpha<SceneT>::Options opt;
  opt.rho_inf = rho;
  opt.projection_masses = masses;
  integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
  EnergyRun r;
  long iterations = 0;
  const test::EnergyDrift e = test::energy_drift(scene, s, std::lround(t_end / h), every, [&](system::State<SceneT>& x) {
    const integrators::StepReport rep = ga.step(scene, data, x, h);
    iterations += rep.iterations;
    r.max_iterations = std::max(r.max_iterations, rep.iterations);
    r.violation = std::max(r.violation, rep.constraint_violation);
    for (int b = 0; b < SceneT::num_bodies; ++b)
      r.omega_max = std::max(r.omega_max, x.v.template segment<3>(SceneT::v_offset(b) + 3).norm());
    return rep.status;
  });
  r.drift_first = e.drift_first;
  r.drift_second = e.drift_second;
  r.kin_max = e.kin_max;
  r.steps = e.steps;
  r.mean_iterations = static_cast<double>(iterations) / static_cast<double>(e.steps);
  return r;
}
}  // namespace

TEST_CASE("hard case 1c: generalized-alpha, 1 ms, rho_inf = 1: ten-link chain over 10 s keeps its energy" *
          doctest::test_suite("long")) {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  // Released 30 deg below the horizontal: a gentler motion than the horizontal release (1d),
  // whose whip excites the fast coupled modes.
  const EnergyRun r = run_energy(scene, scenes::chain_initial_state(scene, 1.0, -M_PI / 6), 1e-3, 10.0, 1.0);
  MESSAGE("GA 1 ms, rho 1, 10 s (30 deg release): energy drift / peak T " << r.drift_first / r.kin_max
                                                                          << " (0-5 s), " << r.drift_second / r.kin_max
                                                                          << " (5-10 s); max violation "
                                                                          << r.violation << " m; Newton "
                                                                          << r.mean_iterations << " it/step; fastest link "
                                                                          << r.omega_max << " rad/s");
  // Measured 2.79e-6 (0-5 s) and 2.13e-6 (5-10 s) of peak T (rho_inf = 1 adds no damping; what
  // there is, is the O(h^2) truncation at 1 ms, hard case 1e). The chain's motion is chaotic over
  // 10 s, so round-off differences between compilers move the value: bound ~4x, 1e-5.
  CHECK(r.drift_first / r.kin_max <= 1e-5);
  CHECK(r.drift_second / r.kin_max <= 1e-5);
  // No secular growth: the second half drifts no more than the first (to within a factor 2 for
  // the different motion in each half).
  CHECK(r.drift_second <= 2.0 * r.drift_first);
  CHECK(r.violation <= 1e-9);
}

TEST_CASE("hard case 1d: the seed's horizontal release, 1 ms, rho_inf = 1, 10 s: every step succeeds" *
          doctest::test_suite("long")) {
  constexpr int NM = 4;
  const auto link = scenes::make_link<NM>({});
  const auto scene = scenes::make_pendulum_chain<10, NM>(link);
  const EnergyRun r = run_energy(scene, scenes::chain_initial_state(scene), 1e-3, 10.0, 1.0);
  const EnergyRun held = run_energy(scene, scenes::chain_initial_state(scene), 1e-3, 10.0, 1.0, 10,
                                    stabilization::ProjectionMasses::held);
  MESSAGE("the same with the projection refactored at the corrected state (held): energy drift / peak T "
          << held.drift_first / held.kin_max << " (0-5 s), " << held.drift_second / held.kin_max << " (5-10 s)");
  MESSAGE("GA 1 ms, rho 1, 10 s (horizontal release): energy drift / peak T "
          << r.drift_first / r.kin_max << " (0-5 s), " << r.drift_second / r.kin_max << " (5-10 s); max violation "
          << r.violation << " m; Newton " << r.mean_iterations << " it/step, max " << r.max_iterations
          << "; fastest link " << r.omega_max << " rad/s (first bending mode " << std::sqrt(link.omega2[0])
          << " rad/s, coupled modes up to " << link.max_frequency << " rad/s)");
  // The whip excites the fast coupled modes (h omega ~ 3.4 at 1 ms), which take up energy that
  // no 1 ms step resolves (RK4 at 0.2 ms loses 5.8 %, hard case 1b; DOPRI5 at ~2e-5 s keeps it,
  // hard case 1). Required here: the step never fails and energy stays bounded. Measured (clang-14):
  // 1.80e-3 in the first half with either projection (equal to 6 digits), 4.1e-2 in the second
  // with the default and 3.7e-2 refactoring at the corrected state (held); 3.5e-2 when the default
  // reuses its factorisation only after corrections below 1e-8. After the whip the motion is
  // chaotic, so any change of rounding moves the second half's figure by tens of percent.
  // Bound: about twice the largest measured.
  CHECK(r.drift_first / r.kin_max <= 3e-3);
  CHECK(r.drift_second / r.kin_max <= 0.1);
  CHECK(held.drift_second / held.kin_max <= 0.1);
  CHECK(r.violation <= 1e-9);
}

TEST_CASE("hard case 1e: the rigid ten-link chain's energy error at 1 ms is second-order truncation" *
          doctest::test_suite("long")) {
  // Same horizontal release with rigid links (NM = 0): what the 1 ms step costs in energy without
  // any flexible mode. Halving h must cut the error ~4x (order 2).
  const auto scene = scenes::make_pendulum_chain<10, 0>(scenes::make_link<0>({}));
  const EnergyRun a = run_energy(scene, scenes::chain_initial_state(scene), 1e-3, 10.0, 1.0);
  const EnergyRun b = run_energy(scene, scenes::chain_initial_state(scene), 5e-4, 10.0, 1.0, 20);
  const double ea = std::max(a.drift_first, a.drift_second) / a.kin_max, eb = std::max(b.drift_first, b.drift_second) / b.kin_max;
  MESSAGE("rigid chain, GA rho 1, 10 s: energy error / peak T " << ea << " at 1 ms, " << eb << " at 0.5 ms (ratio "
                                                                << ea / eb << ")");
  CHECK(ea / eb > 2.5);
  CHECK(ea / eb < 6.0);
}

TEST_CASE("hard case 2: stiff chain (E x 1000): RK4 refuses 1 ms, generalized-alpha at 1 ms matches a 10 us "
          "reference" * doctest::test_suite("long")) {
  constexpr int NM = 4;
  scenes::LinkSpec spec;
  spec.material = fem::Material::from_poisson(2.0e14, 0.3, 7800.0);
  const auto link = scenes::make_link<NM>(spec);
  const auto scene = scenes::make_pendulum_chain<10, NM>(link);
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  MESSAGE("stiff link: lowest mode " << std::sqrt(link.omega2[0]) / (2 * M_PI) << " Hz, max coupled frequency "
                                     << link.max_frequency / (2 * M_PI) << " Hz");
  CHECK(link.max_frequency / (2 * M_PI) > 5e3);

  // Explicit beyond its limit: refused with a status, the state untouched.
  integrators::RK4<SceneT> rk4(scene);
  const double h_limit = rk4.step_limit();
  system::State s = scenes::chain_initial_state(scene);
  const system::State s0 = s;
  CHECK(rk4.step(scene, data, s, 1e-3).status == Status::step_unstable);
  test::check_untouched(s0, s);
  // The limit is real: with the check off, 1.5 x the limit explodes within 400 steps, while
  // 0.9 x the limit stays bounded.
  typename integrators::RK4<SceneT>::Options unchecked;
  unchecked.check_stability = false;
  unchecked.project = false;
  // Returns max |q| over 400 steps; a failed step (status) counts as infinite growth.
  auto grows = [&](double factor, Status& status) {
    integrators::RK4<SceneT> rk(scene, unchecked);
    system::State x = s0;
    double amax = 0.0;
    status = Status::ok;
    for (int i = 0; i < 400 && status == Status::ok; ++i) {
      status = rk.step(scene, data, x, factor * h_limit).status;
      amax = status == Status::ok ? std::max(amax, x.q.cwiseAbs().maxCoeff()) : 1e300;
    }
    return amax;
  };
  Status st_stable = Status::ok, st_unstable = Status::ok;
  const double stable = grows(0.9, st_stable), unstable = grows(1.5, st_unstable);
  MESSAGE("RK4 limit " << h_limit << " s: max |q| over 400 steps " << stable << " at 0.9 x (" << to_string(st_stable)
                       << "), " << unstable << " at 1.5 x (" << to_string(st_unstable) << ")");
  CHECK(stable < 20.0);      // the chain is 10 m long
  CHECK(unstable > 1e3);

  // rho_inf = 1 adds no damping to modes at h omega ~ 100, and here Newton stops converging after
  // some hundred steps of 1 ms. Without substeps (max_halvings = 0) the failure must come as a
  // status with the state untouched; with the default substeps the same run must go on.
  for (const int halvings : {0, integrators::GeneralizedAlpha<SceneT>::Options{}.max_halvings}) {
    CAPTURE(halvings);
    typename integrators::GeneralizedAlpha<SceneT>::Options undamped;
    undamped.rho_inf = 1.0;
    undamped.max_halvings = halvings;
    integrators::GeneralizedAlpha<SceneT> ga1(scene, undamped);
    system::State x = s0;
    integrators::StepReport rep;
    int i = 0, substepped = 0;
    for (; i < 1000; ++i) {
      const system::State before = x;
      rep = ga1.step(scene, data, x, 1e-3);
      if (rep.status != Status::ok) {
        test::check_untouched(before, x);
        break;
      }
      substepped += rep.substeps > 1;
    }
    const std::string outcome = rep.status == Status::ok ? std::string("all 1000 steps ok")
                                                         : "stopped at step " + std::to_string(i) + " with " +
                                                               std::string(to_string(rep.status));
    MESSAGE("stiff chain, GA 1 ms rho 1, max_halvings " << halvings << ": " << outcome << ", " << substepped
                                                        << " steps in substeps");
    if (halvings == 0) {
      // The known limit (docs/stability.md) substeps lift: documented, not required, so that a
      // better Newton matrix does not fail the test. The failure path (status, state untouched)
      // is provoked deterministically in test_generalized_alpha.cpp ("substeps that succeed
      // before one fails").
      WARN(rep.status != Status::ok);
    } else {
      CHECK(rep.status == Status::ok);
      CHECK(substepped > 0);
    }
    CHECK(x.q.allFinite());
  }
  // Reference: RK4 at 10 us (h omega_max = 1.1). Implicit: 1 ms, rho_inf = 0.8.
  const double t_end = 1.0;
  system::State ref = s0, ga_state = s0;
  for (long i = 0; i < std::lround(t_end / 1e-5); ++i) REQUIRE(rk4.step(scene, data, ref, 1e-5).status == Status::ok);
  typename integrators::GeneralizedAlpha<SceneT>::Options opt;
  opt.rho_inf = 0.8;
  integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
  for (int i = 0; i < 1000; ++i) REQUIRE(ga.step(scene, data, ga_state, 1e-3).status == Status::ok);
  double worst = 0.0;
  for (int b = 0; b < 10; ++b)
    worst = std::max(worst, (frame_tip<SceneT>(ga_state, b) - frame_tip<SceneT>(ref, b)).norm());
  MESSAGE("stiff chain, 1 s: generalized-alpha 1 ms vs RK4 10 us, max frame-tip distance " << worst << " m");
  CHECK(worst < 1e-3);
}

TEST_CASE("hard case 4: masses differing by 1e4 and first modes from 0.8 Hz to 1.6 kHz in one chain" *
          doctest::test_suite("long")) {
  constexpr int NM = 4;
  scenes::LinkSpec soft, steel, light;
  soft.material = fem::Material::from_poisson(4.8e8, 0.3, 7800.0);    // first mode ~0.8 Hz
  light.material = fem::Material::from_poisson(2.0e11, 0.3, 0.78);    // 1e-4 of the mass, ~1.6 kHz
  const auto l_soft = scenes::make_link<NM>(soft), l_steel = scenes::make_link<NM>(steel),
             l_light = scenes::make_link<NM>(light);
  MESSAGE("first modes: " << std::sqrt(l_soft.omega2[0]) / (2 * M_PI) << ", " << std::sqrt(l_steel.omega2[0]) / (2 * M_PI)
                          << ", " << std::sqrt(l_light.omega2[0]) / (2 * M_PI) << " Hz; masses " << l_soft.mass << ", "
                          << l_steel.mass << ", " << l_light.mass << " kg");
  CHECK(std::sqrt(l_soft.omega2[0]) / (2 * M_PI) < 1.0);
  CHECK(l_steel.mass / l_light.mass == doctest::Approx(1e4));
  // Heavy soft link, feather-light stiff link, steel link, light link: spinning in the plane
  // without gravity (a soft link under gravity would sag far beyond small deformation).
  const auto scene = system::make_scene(
      hana::make_tuple(l_soft, l_light, l_steel, l_light),
      hana::make_tuple(joints::Revolute<joints::ground, 0>{0, 0, {}}, joints::Revolute<0, 1>{1, 0, {}},
                       joints::Revolute<1, 2>{1, 0, {}}, joints::Revolute<2, 3>{1, 0, {}}),
      hana::make_tuple());
  using SceneT = std::decay_t<decltype(scene)>;
  system::State s0 = system::initial_state(scene);
  const double spin = 1.0;  // rad/s about z: centripetal loads deform the soft link
  for (int b = 0; b < 4; ++b) {
    s0.q[SceneT::q_offset(b)] = b;
    s0.v[SceneT::v_offset(b) + 1] = spin * b;
    s0.v[SceneT::v_offset(b) + 5] = spin;
  }
  // The three solvers agree on the accelerations at this extreme state.
  const double disagreement = test::solver_disagreement(scene, s0);
  MESSAGE("solver disagreement at the start: " << disagreement);
  CHECK(disagreement <= 1e-8);
  // Conservative scene: rho_inf = 1 keeps the energy over 5 s at 1 ms.
  const EnergyRun r = run_energy(scene, s0, 1e-3, 5.0, 1.0);
  MESSAGE("mass/stiffness ratios, GA 1 ms rho 1, 5 s: energy drift / peak T " << std::max(r.drift_first, r.drift_second) / r.kin_max
                                                                              << ", violation " << r.violation
                                                                              << " m, Newton " << r.mean_iterations
                                                                              << " it/step");
  // Measured 6.25e-10 of peak T (slow spin: the O(h^2) truncation is tiny); bound ~5x, 3e-9.
  CHECK(std::max(r.drift_first, r.drift_second) / r.kin_max <= 3e-9);
  CHECK(r.violation <= 1e-9);
}

TEST_CASE("hard case 5: 1e6 steps of the single flexible pendulum, no NaN, energy bounded" *
          doctest::test_suite("long")) {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<1, NM>(scenes::make_link<NM>({}));
  const EnergyRun r = run_energy(scene, scenes::chain_initial_state(scene), 1e-3, 1000.0, 1.0, 1000);
  MESSAGE("single pendulum, 1e6 steps of 1 ms (1000 s): energy drift / peak T " << r.drift_first / r.kin_max
                                                                                << " (first half), "
                                                                                << r.drift_second / r.kin_max
                                                                                << " (second half), violation "
                                                                                << r.violation << " m");
  CHECK(r.steps == 1000000);
  // Measured 1.39e-6 (first half) and 1.61e-6 (second half) of peak T: a bounded oscillation of
  // the O(h^2) truncation, no growth over 1e6 steps; bound 3x the larger, 5e-6.
  CHECK(r.drift_first / r.kin_max <= 5e-6);
  CHECK(r.drift_second / r.kin_max <= 5e-6);
  CHECK(r.drift_second <= 2.0 * r.drift_first + 1e-9 * r.kin_max);
}

TEST_CASE("hard case 3b: a flexible four-bar passing close to its singular (folded) positions" *
          doctest::test_suite("long")) {
  // Spatial RSSR four-bar with all links 1 m and ground pivots 1 - eps apart: near crank angle 0
  // the crank tip almost meets the far pivot and coupler and rocker nearly fold onto each other
  // (angle ~eps), the parallelogram's change point; exactly at eps = 0 the loop Jacobian loses
  // rank there. Spinning without gravity, so energy is conserved. (At 2 pi rad/s the passage
  // through the fold drives the links past 25 rad/s and Newton at 1 ms stops converging; 2 rad/s
  // is what a 1 ms step resolves.)
  constexpr int NM = 4;
  const double eps = 1e-2;
  const auto link = scenes::make_link<NM>({});
  joints::GroundAnchor<double> far_pivot;
  far_pivot.point = Vector3d(1.0 - eps, 0.0, 0.0);
  const auto scene = system::make_scene(
      hana::make_tuple(link, link, link),
      hana::make_tuple(joints::Revolute<joints::ground, 0>{0, 0, {}}, joints::Spherical<0, 1>{1, 0, {}},
                       joints::Spherical<1, 2>{1, 0, {}}, joints::Revolute<2, joints::ground>{1, 0, far_pivot}),
      hana::make_tuple());
  using SceneT = std::decay_t<decltype(scene)>;
  // Assemble at crank angle 90 deg: B on the crank, C on both circles (upper branch).
  const Vector3d A = Vector3d::Zero(), B(0.0, 1.0, 0.0), D = far_pivot.point;
  const Vector3d mid = 0.5 * (B + D), across = Vector3d::UnitZ().cross(D - B).normalized();
  const Vector3d C = mid + std::sqrt(1.0 - 0.25 * (D - B).squaredNorm()) * across * (across.y() > 0 ? 1.0 : -1.0);
  system::State s = system::initial_state(scene);
  auto place = [&](int b, const Vector3d& from, const Vector3d& to) {
    const Eigen::Quaterniond p(Eigen::AngleAxisd(std::atan2((to - from).y(), (to - from).x()), Vector3d::UnitZ()));
    s.q.segment<3>(SceneT::q_offset(b)) = from;
    s.q.segment<4>(SceneT::q_offset(b) + 3) << p.w(), p.x(), p.y(), p.z();
  };
  place(0, A, B);
  place(1, B, C);
  place(2, C, D);
  // Rigid-body velocities of the loop for a crank rate w0 (planar velocity closure
  // v_B + w1 ez x (C - B) = w2 ez x (C - D)), modes at rest: no impulsive start.
  const double w0 = 2.0;
  const Vector3d ez = Vector3d::UnitZ(), vB = w0 * ez.cross(B - A);
  Eigen::Matrix2d K;
  K.col(0) = ez.cross(C - B).head<2>();
  K.col(1) = -ez.cross(C - D).head<2>();
  const Eigen::Vector2d w12 = K.lu().solve(-vB.head<2>());
  const double w[3] = {w0, w12[0], w12[1]};
  const Vector3d v_origin[3] = {Vector3d::Zero(), vB, vB + w12[0] * ez.cross(C - B)};
  for (int b = 0; b < 3; ++b) {
    s.v.segment<3>(SceneT::v_offset(b)) = v_origin[b];
    s.v[SceneT::v_offset(b) + 5] = w[b];
  }
  system::SceneData<SceneT> data(scene);
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  REQUIRE(data.value.cwiseAbs().maxCoeff() < 1e-12);
  Eigen::VectorXd c_dot(SceneT::nc);
  system::constraint_rate(data, s.v, c_dot);
  REQUIRE(c_dot.cwiseAbs().maxCoeff() < 1e-12);

  typename integrators::GeneralizedAlpha<SceneT>::Options opt;
  opt.rho_inf = 1.0;
  integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
  double min_sin = 1.0, worst_violation = 0.0;
  int passages = 0;
  bool near = false;
  const test::EnergyDrift e = test::energy_drift(scene, s, 6000, 10, [&](system::State<SceneT>& x) {
    const integrators::StepReport rep = ga.step(scene, data, x, 1e-3);
    worst_violation = std::max(worst_violation, rep.constraint_violation);
    // Angle between coupler and rocker axes: sin -> 0 at the folded position.
    const Vector3d x1 = frame_tip<SceneT>(x, 1) - x.q.segment<3>(SceneT::q_offset(1));
    const Vector3d x2 = frame_tip<SceneT>(x, 2) - x.q.segment<3>(SceneT::q_offset(2));
    const double sin_angle = x1.cross(x2).norm();
    min_sin = std::min(min_sin, sin_angle);
    if (!near && sin_angle < 3.0 * eps) ++passages;
    near = sin_angle < 3.0 * eps;
    return rep.status;
  });
  const double e0 = e.e0, drift = e.drift();
  MESSAGE("four-bar, eps = " << eps << ", 6 s at 1 ms: " << passages << " passages with sin(coupler, rocker) < 3 eps, min "
                             << min_sin << "; energy drift / E " << drift / e0 << "; max violation " << worst_violation
                             << " m");
  CHECK(passages >= 2);
  CHECK(min_sin < 1.5 * eps);
  CHECK(drift / e0 <= 1e-3);
  CHECK(worst_violation <= 1e-9);
}

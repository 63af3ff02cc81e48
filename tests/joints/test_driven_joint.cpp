// Driven (rheonomic) joints: a revolute joint's angle or a prismatic joint's stroke follows a
// schedule (joints::DrivenJoint). Checked: the constraint rate c_dot = J v + c_t and gamma
// against central differences in time along a motion; the joint follows its schedule to the
// projection's tolerance with each integrator; the torque the drive needs on a rigid link is
// I theta_dd (read back as the joint's reaction); the three solvers agree on a driven
// flexible chain; with projection or Baumgarte on the schedule (position, time and c_t) is what
// the stabilisation holds.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <type_traits>

#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/effects/gravity.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/residual.hpp"
#include "flexcond/system/sensors.hpp"
#include "flexcond/stabilization/baumgarte.hpp"
#include "support/random_state.hpp"
#include "support/runs.hpp"
#include "support/solver_agreement.hpp"

using namespace flexcond;
namespace hana = boost::hana;
using joints::JointKind;

namespace {

// Drift bounds without projection, about ten times what was measured (generalized-alpha at 1 ms
// 8.1e-7 rad, 1.9e-6 rad/s: its O(h^2) error; RK4 4.6e-14 rad, 6.6e-14 rad/s and Dormand-Prince
// 1.0e-13 rad: round-off). A wrong c_t or gamma drifts by orders of magnitude more.
constexpr double GA_ANGLE_TOL = 1e-5, GA_RATE_TOL = 2e-5, RK4_ANGLE_TOL = 1e-12, RK4_RATE_TOL = 1e-12,
                 DP_ANGLE_TOL = 1e-11;
// With projection: the projection stops at max |c| <= 1e-12 (ProjectionOptions::tolerance) and
// its velocity step leaves |J v + c_t| at round-off. Measured: generalized-alpha 2.8e-16 rad,
// RK4 3.8e-14 rad and Dormand-Prince 1.3e-13 rad (their own error, below the projection's
// tolerance), rates 0; the flexible pair 6.7e-16 (|c|), 8.9e-16 (|c_dot|). Bounds 1e-11 and
// 1e-10: ten times the tolerance, and far below what a missing c_t (~1 rad/s) or a projection at
// the wrong time (h theta_d' ~ 1e-3 rad) leaves.
// With Baumgarte (alpha = beta = 20 /s), projection off. Measured: generalized-alpha 8.9e-8 rad,
// 8.5e-7 rad/s (damped from 8.1e-7 rad, 1.9e-6 rad/s unstabilised); RK4 1.5e-11 rad, 5.6e-10
// rad/s and Dormand-Prince 4.3e-10 rad, 1.1e-8 rad/s (the stabilised error dynamics, beta^2 =
// 400 /s^2, are what they integrate now). Bounds: the angle 4.5x (generalized-alpha: below the
// unstabilised drift, so the stabilisation must act), the rest about 10x.
constexpr double PROJECTED_ANGLE_TOL = 1e-11, PROJECTED_RATE_TOL = 1e-10, GA_BAUMGARTE_ANGLE_TOL = 4e-7,
                 GA_BAUMGARTE_RATE_TOL = 5e-6, RK4_BAUMGARTE_ANGLE_TOL = 2e-10, RK4_BAUMGARTE_RATE_TOL = 5e-9,
                 DP_BAUMGARTE_ANGLE_TOL = 5e-9, DP_BAUMGARTE_RATE_TOL = 1e-7;

/// theta_d(t) = 0.4 sin(3 t) + 0.2 t^2.
struct Swing {
  joints::Drive<double> operator()(double t) const noexcept {
    return {0.4 * std::sin(3 * t) + 0.2 * t * t, 1.2 * std::cos(3 * t) + 0.4 * t, -3.6 * std::sin(3 * t) + 0.4};
  }
};
/// s_d(t) = 0.1 + 0.05 sin(5 t).
struct Stroke {
  joints::Drive<double> operator()(double t) const noexcept {
    return {0.1 + 0.05 * std::sin(5 * t), 0.25 * std::cos(5 * t), -1.25 * std::sin(5 * t)};
  }
};

// The suite's link as a rigid prism: m = rho a^2 L, I about an end m (L^2/3 + a^2/12).
constexpr double mass = 7800.0 * 0.02 * 0.02 * 1.0;
constexpr double I_end = mass * (1.0 / 3.0 + 0.02 * 0.02 / 12.0);

/// A driven flexible link 0 on the ground and a second link pinned (or sliding) on it.
template <JointKind K, class Schedule, int NM = 4>
auto driven_pair(Schedule schedule) {
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  joints::GroundAnchor<double> pivot;
  return system::make_scene(hana::make_tuple(link, link),
                            hana::make_tuple(joints::make_driven<JointKind::revolute, joints::ground, 0>(Swing{}, 0, 0, pivot),
                                             joints::make_driven<K, 0, 1>(schedule, 1, 0)),
                            hana::make_tuple(effects::Gravity{}));
}

/// Along q(tau) = q (+) tau v, t = t0 + tau: d/dtau c = J v + c_t and d/dtau (J v + c_t) = -gamma
/// at fixed v (central differences, step 1e-6).
template <class SceneT>
void check_time_derivatives(const SceneT& scene, unsigned seed) {
  const system::State<SceneT> s = test::random_state(scene, seed);
  const double t0 = 0.37, dt = 1e-6;
  const auto at = [&](double tau, auto& data) {
    Eigen::VectorXd q = s.q;
    system::retract<SceneT>(q, tau * s.v);
    data.time = t0 + tau;
    REQUIRE(system::evaluate_kinematics(scene, data, q, s.v) == Status::ok);
  };
  system::SceneData<SceneT> d0(scene), dp(scene), dm(scene);
  at(0.0, d0);
  at(dt, dp);
  at(-dt, dm);
  Eigen::VectorXd rate0(SceneT::nc), ratep(SceneT::nc), ratem(SceneT::nc);
  system::constraint_rate(d0, s.v, rate0);
  system::constraint_rate(dp, s.v, ratep);
  system::constraint_rate(dm, s.v, ratem);
  const Eigen::VectorXd fd_rate = (dp.value - dm.value) / (2 * dt);
  const Eigen::VectorXd fd_gamma = -(ratep - ratem) / (2 * dt);
  INFO("c_dot = " << rate0.transpose() << "\nfd    = " << fd_rate.transpose());
  CHECK((fd_rate - rate0).norm() <= 1e-7 * std::max(1.0, rate0.norm()));
  INFO("gamma = " << d0.gamma.transpose() << "\nfd    = " << fd_gamma.transpose());
  CHECK((fd_gamma - d0.gamma).norm() <= 1e-6 * std::max(1.0, d0.gamma.norm()));
}

/// A rigid link on a driven revolute at the ground (the Swing schedule), no gravity.
auto driven_rigid_link() {
  joints::GroundAnchor<double> pivot;
  return system::make_scene(hana::make_tuple(scenes::make_link<0>({})),
                            hana::make_tuple(joints::make_driven<JointKind::revolute, joints::ground, 0>(Swing{}, 0, 0, pivot)),
                            hana::make_tuple());
}
}  // namespace

TEST_CASE("driven joints: c_dot = J v + c_t and gamma equal differences in time along the motion") {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    check_time_derivatives(driven_pair<JointKind::revolute>(Swing{}), seed);
    check_time_derivatives(driven_pair<JointKind::prismatic>(Stroke{}), seed);
  }
}

TEST_CASE("driven revolute: a rigid link follows its schedule, and the drive torque is I theta_dd") {
  const auto scene = driven_rigid_link();
  using SceneT = std::decay_t<decltype(scene)>;
  static_assert(SceneT::rheonomic && SceneT::nc == 6);
  // Projection off: with it the schedule would hold to its tolerance whatever c_t and gamma were.
  // Without it the drive row is held only at acceleration level (Phi_q v_dot = gamma), so a wrong
  // c_t or gamma (a missing theta_d'' term alone) would drift by ~0.1 rad within the second; what
  // remains is the integrator's own error.
  const auto follow = [&](auto integrator, double angle_tol, double rate_tol, const std::string& name) {
    INFO(name);
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = system::initial_state(scene);
    s.angular_velocity(0).z() = Swing{}(0.0).rate;  // consistent start
    double worst_angle = 0.0, worst_rate = 0.0;
    for (int i = 0; i < 1000; ++i) {
      REQUIRE(integrator.step(scene, data, s, 1e-3).status == Status::ok);
      const system::JointMotion<double> m = system::revolute_motion<0>(scene, s);
      worst_angle = std::max(worst_angle, std::abs(m.angle - Swing{}(s.t).value));
      worst_rate = std::max(worst_rate, std::abs(m.rate - Swing{}(s.t).rate));
    }
    MESSAGE(name << ", no projection: schedule followed to " << worst_angle << " rad, " << worst_rate << " rad/s");
    CHECK(worst_angle <= angle_tol);
    CHECK(worst_rate <= rate_tol);
  };
  {
    typename integrators::GeneralizedAlpha<SceneT>::Options opt;
    opt.project = false;
    follow(integrators::GeneralizedAlpha<SceneT>(scene, opt), GA_ANGLE_TOL, GA_RATE_TOL, "generalized-alpha");
  }
  {
    typename integrators::RK4<SceneT>::Options opt;
    opt.project = false;
    follow(integrators::RK4<SceneT>(scene, opt), RK4_ANGLE_TOL, RK4_RATE_TOL, "RK4");
  }
  {
    typename integrators::DormandPrince45<SceneT>::Options opt;
    opt.project = false;
    integrators::DormandPrince45<SceneT> dp(scene, opt);
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = system::initial_state(scene);
    s.angular_velocity(0).z() = Swing{}(0.0).rate;
    double h = 1e-3, worst = 0.0;
    REQUIRE(test::dopri_run_to(scene, data, dp, s, 1.0, h, [&](const auto&, const system::State<SceneT>& st) {
              worst = std::max(worst, std::abs(system::revolute_motion<0>(scene, st).angle - Swing{}(st.t).value));
            }).status == Status::ok);
    MESSAGE("Dormand-Prince, no projection: schedule followed to " << worst << " rad");
    CHECK(worst <= DP_ANGLE_TOL);
  }
  // The torque the ground puts on the link about z equals I_end theta_dd (no gravity; the pivot
  // force keeps the centre on its circle and has no moment about the pivot).
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = system::initial_state(scene);
  s.angular_velocity(0).z() = Swing{}(0.0).rate;
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  for (int i = 0; i < 500; ++i) REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  const system::Wrench<double> w = system::joint_reaction<0>(scene, data, ga.multipliers_at_end());
  CHECK(w.torque.z() == doctest::Approx(I_end * Swing{}(s.t).acceleration).epsilon(1e-6));
}

TEST_CASE("driven joints with projection or Baumgarte on: the schedule is the target of the stabilisation") {
  // With projection on, the projection must take the schedule at the step's end time t + h (the
  // position rows) and the drive's c_t (the velocity step drives J v + c_t to zero, not J v):
  // then angle and rate follow to the projection's tolerance (1e-12 on |c|) even with
  // generalized-alpha, whose unprojected drift is 8.1e-7 rad. Without c_t the velocity projection
  // would stop the drive (rate error ~1 rad/s); at the wrong time it would lag theta_d by h theta_d'.
  // With Baumgarte on (projection off), the stabilised acceleration rows must use the full
  // c_dot = J v + c_t: without c_t the 2 alpha c_dot term alone brakes the drive.
  const auto scene = driven_rigid_link();
  using SceneT = std::decay_t<decltype(scene)>;
  const stabilization::Baumgarte baumgarte{20.0, 20.0};  // 1/s: the drift's time constant 25 ms
  // Fixed steps of 1 ms (RK4, generalized-alpha) or Dormand-Prince's own, over 1 s; the schedule
  // error after every step.
  const auto follow = [&](auto integrator, double angle_tol, double rate_tol, const std::string& name) {
    INFO(name);
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = system::initial_state(scene);
    s.angular_velocity(0).z() = Swing{}(0.0).rate;
    double worst_angle = 0.0, worst_rate = 0.0, h = 1e-3;
    const auto measure = [&](const system::State<SceneT>& st) {
      const system::JointMotion<double> m = system::revolute_motion<0>(scene, st);
      worst_angle = std::max(worst_angle, std::abs(m.angle - Swing{}(st.t).value));
      worst_rate = std::max(worst_rate, std::abs(m.rate - Swing{}(st.t).rate));
    };
    if constexpr (std::is_same_v<decltype(integrator), integrators::DormandPrince45<SceneT>>) {
      REQUIRE(test::dopri_run_to(scene, data, integrator, s, 1.0, h, [&](const auto&, const auto& st) { measure(st); })
                  .status == Status::ok);
    } else {
      for (int i = 0; i < 1000; ++i) {
        REQUIRE(integrator.step(scene, data, s, h).status == Status::ok);
        measure(s);
      }
    }
    MESSAGE(name << ": schedule followed to " << worst_angle << " rad, " << worst_rate << " rad/s");
    CHECK(worst_angle <= angle_tol);
    CHECK(worst_rate <= rate_tol);
  };
  // Projection on (the default of RK4 and generalized-alpha): the projection's own tolerance.
  follow(integrators::GeneralizedAlpha<SceneT>(scene), PROJECTED_ANGLE_TOL, PROJECTED_RATE_TOL,
         "generalized-alpha, projection on");
  follow(integrators::RK4<SceneT>(scene), PROJECTED_ANGLE_TOL, PROJECTED_RATE_TOL, "RK4, projection on");
  {
    typename integrators::DormandPrince45<SceneT>::Options opt;
    opt.project = true;
    follow(integrators::DormandPrince45<SceneT>(scene, opt), PROJECTED_ANGLE_TOL, PROJECTED_RATE_TOL,
           "Dormand-Prince, projection on");
  }
  // Baumgarte on, projection off.
  {
    typename integrators::GeneralizedAlpha<SceneT>::Options opt;
    opt.project = false;
    opt.baumgarte = baumgarte;
    follow(integrators::GeneralizedAlpha<SceneT>(scene, opt), GA_BAUMGARTE_ANGLE_TOL, GA_BAUMGARTE_RATE_TOL,
           "generalized-alpha, Baumgarte");
  }
  {
    typename integrators::RK4<SceneT>::Options opt;
    opt.project = false;
    opt.baumgarte = baumgarte;
    follow(integrators::RK4<SceneT>(scene, opt), RK4_BAUMGARTE_ANGLE_TOL, RK4_BAUMGARTE_RATE_TOL, "RK4, Baumgarte");
  }
  {
    typename integrators::DormandPrince45<SceneT>::Options opt;
    opt.project = false;
    opt.baumgarte = baumgarte;
    follow(integrators::DormandPrince45<SceneT>(scene, opt), DP_BAUMGARTE_ANGLE_TOL, DP_BAUMGARTE_RATE_TOL,
           "Dormand-Prince, Baumgarte");
  }
}

TEST_CASE("driven flexible pair with projection on: every row, the drives' included, at position and velocity level") {
  // Both drives (revolute on the ground, prismatic or revolute between the links) through the
  // projection of generalized-alpha (default options): |c| and |J v + c_t| at the projection's
  // tolerance after every step, where without projection they drift to 1e-6.
  const auto check = [](const auto& scene, auto start, const std::string& name) {
    using SceneT = std::decay_t<decltype(scene)>;
    INFO(name);
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = start;
    integrators::GeneralizedAlpha<SceneT> ga(scene);
    Eigen::VectorXd c_dot(SceneT::nc);
    double worst = 0.0, worst_rate = 0.0;
    for (int i = 0; i < 500; ++i) {
      REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
      data.time = s.t;
      REQUIRE(system::evaluate_kinematics(scene, data, s.q, s.v) == Status::ok);
      system::constraint_rate(data, s.v, c_dot);
      worst = std::max(worst, data.value.cwiseAbs().maxCoeff());
      worst_rate = std::max(worst_rate, c_dot.cwiseAbs().maxCoeff());
    }
    MESSAGE(name << ", projection on: largest |c| " << worst << ", largest |c_dot| " << worst_rate);
    CHECK(worst <= PROJECTED_ANGLE_TOL);
    CHECK(worst_rate <= PROJECTED_RATE_TOL);
  };
  const double w0 = Swing{}(0.0).rate;
  {
    const auto scene = driven_pair<JointKind::prismatic>(Stroke{});
    auto s = system::initial_state(scene);
    s.position(1) = Vector3d(1.0, 0.0, Stroke{}(0.0).value);
    s.angular_velocity(0).z() = w0;
    s.angular_velocity(1).z() = w0;
    s.velocity(1) = Vector3d(0.0, w0, Stroke{}(0.0).rate);
    check(scene, s, "driven prismatic on a driven revolute");
  }
  {
    const auto scene = driven_pair<JointKind::revolute>(Swing{});
    auto s = system::initial_state(scene);
    // Link 1 turns by the schedule relative to link 0: absolute rate 2 w0 at t = 0, angle 0.
    s.position(1) = Vector3d(1.0, 0.0, 0.0);
    s.angular_velocity(0).z() = w0;
    s.angular_velocity(1).z() = 2 * w0;
    s.velocity(1) = Vector3d(0.0, w0, 0.0);
    check(scene, s, "driven revolute on a driven revolute");
  }
}

TEST_CASE("driven prismatic: the stroke follows its schedule") {
  const auto scene = driven_pair<JointKind::prismatic>(Stroke{});
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = system::initial_state(scene);
  // Link 1 slides along z_i of link 0's tip node (global z), orientation locked to link 0.
  const double w0 = Swing{}(0.0).rate;
  s.position(1) = Vector3d(1.0, 0.0, Stroke{}(0.0).value);
  s.angular_velocity(0).z() = w0;
  s.angular_velocity(1).z() = w0;
  s.velocity(1) = Vector3d(0.0, w0, Stroke{}(0.0).rate);
  // Projection off (as for the revolute above): the stroke row holds only through c_t and gamma.
  typename integrators::GeneralizedAlpha<SceneT>::Options opt;
  opt.project = false;
  integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
  double worst = 0.0;
  for (int i = 0; i < 500; ++i) {
    REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
    REQUIRE(system::evaluate_kinematics(scene, data, s.q, s.v) == Status::ok);
    worst = std::max(worst, data.value.cwiseAbs().maxCoeff());
  }
  MESSAGE("driven prismatic, no projection: largest constraint value (stroke row included) " << worst);
  CHECK(worst <= 1e-5);  // generalized-alpha's O(h^2) drift, as the revolute's GA_ANGLE_TOL
}

TEST_CASE("driven joints: the three solvers agree on a driven flexible chain") {
  double worst = 0.0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    worst = std::max(worst, test::solver_disagreement(driven_pair<JointKind::revolute>(Swing{}),
                                                     test::random_state(driven_pair<JointKind::revolute>(Swing{}), seed)));
    worst = std::max(worst, test::solver_disagreement(driven_pair<JointKind::prismatic>(Stroke{}),
                                                     test::random_state(driven_pair<JointKind::prismatic>(Stroke{}), seed)));
  }
  MESSAGE("driven pairs: largest relative solver disagreement " << worst);
  // Rounding alone, amplified by the conditioning of the random states: measured 1.5e-10 with
  // clang-14 (the built-in joints of test_solvers_agree stay below 1e-10). A wrong row of the
  // driven joint's Jacobian or rate term gives a disagreement of order one.
  CHECK(worst <= 1e-9);
}

TEST_CASE("driven joints under the values-only evaluation: evaluated in full, c_t included") {
  // system::JointDepth::values forms only the built-in joints' values; a driven joint's rows and
  // c_t are evaluated in full, so they equal a full evaluation's at the same state and time.
  const auto scene = driven_pair<JointKind::prismatic>(Stroke{});
  using SceneT = std::decay_t<decltype(scene)>;
  const system::State<SceneT> s = test::random_state(scene, 41);
  system::SceneData<SceneT> x(scene), fresh(scene);
  x.time = fresh.time = 0.3;
  REQUIRE(system::evaluate_kinematics<system::JointDepth::values>(scene, x, s.q, s.v) == Status::ok);
  REQUIRE(system::evaluate(scene, fresh, s.q, s.v) == Status::ok);
  CHECK(fresh.c_t.cwiseAbs().maxCoeff() > 0.0);  // the drives move: c_t is not trivially zero
  CHECK(x.value == fresh.value);
  CHECK(x.c_t == fresh.c_t);
  static_for<SceneT::num_joints>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    CHECK(hana::at_c<j>(x.joints).Jy_i == hana::at_c<j>(fresh.joints).Jy_i);
    CHECK(hana::at_c<j>(x.joints).Ja_j == hana::at_c<j>(fresh.joints).Ja_j);
  });
  // With the rates: the driven rows' c_dot = Phi_q v + c_t from their full evaluation.
  REQUIRE(system::evaluate_kinematics<system::JointDepth::values_and_rates>(scene, x, s.q, s.v) == Status::ok);
  VectorN<double, SceneT::nc> rate;
  system::constraint_rate(fresh, s.v, rate);
  CHECK((x.rate - rate).cwiseAbs().maxCoeff() <= 1e-13 * std::max(1.0, rate.cwiseAbs().maxCoeff()));
}

// Driven (rheonomic) joints: a revolute joint's angle or a prismatic joint's stroke follows a
// schedule (joints::DrivenJoint). Checked: the constraint rate c_dot = J v + c_t and gamma
// against central differences in time along a motion; the joint follows its schedule to the
// projection's tolerance with each integrator; the torque the drive needs on a rigid link is
// I theta_dd (read back as the joint's reaction); the three solvers agree on a driven
// flexible chain.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/effects/gravity.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/residual.hpp"
#include "flexcond/system/sensors.hpp"
#include "support/random_state.hpp"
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

}  // namespace

TEST_CASE("driven joints: c_dot = J v + c_t and gamma equal differences in time along the motion") {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    check_time_derivatives(driven_pair<JointKind::revolute>(Swing{}), seed);
    check_time_derivatives(driven_pair<JointKind::prismatic>(Stroke{}), seed);
  }
}

TEST_CASE("driven revolute: a rigid link follows its schedule, and the drive torque is I theta_dd") {
  joints::GroundAnchor<double> pivot;
  const auto scene = system::make_scene(hana::make_tuple(scenes::make_link<0>({})),
                                        hana::make_tuple(joints::make_driven<JointKind::revolute, joints::ground, 0>(Swing{}, 0, 0, pivot)),
                                        hana::make_tuple());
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
    while (s.t < 1.0) {
      const auto r = dp.step(scene, data, s, h);
      REQUIRE(r.status == Status::ok);
      h = r.h_next;
      worst = std::max(worst, std::abs(system::revolute_motion<0>(scene, s).angle - Swing{}(s.t).value));
    }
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
  CHECK(worst <= 1e-10);
}

// Applied loads, actuators, spring-dampers and sensors (effects/loads.hpp, system/sensors.hpp),
// each against something independent: rigid-body mechanics in closed form, the work a wrench
// does through the node Jacobian, momentum from an analytic impulse, energy conservation, the
// weight a hanging chain carries, and bit-identical runs when an effect is physically null; the
// sensors read straight after a step (the HIL path) against a fresh solve, and read_node's
// acceleration on a moving flexible body against differences of its velocity.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "flexcond/effects/loads.hpp"
#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/solvers/conventional.hpp"
#include "flexcond/system/energy.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/sensors.hpp"
#include "support/pendulum_tip.hpp"
#include "support/random_state.hpp"
#include "support/runs.hpp"

using namespace flexcond;
namespace hana = boost::hana;

namespace {

// The suite's link (theory brief section 10): 1 m, 0.02 m square steel section, rotary inertia
// on. As a rigid body its mass and inertia are those of the prism, m = rho a^2 L and, about an
// end, I = m (L^2/3 + a^2/12) (the a^2/12 being the section's rotary inertia).
constexpr double L = 1.0, side = 0.02, rho = 7800.0;
constexpr double mass = rho * side * side * L;
constexpr double I_end = mass * (L * L / 3.0 + side * side / 12.0);
constexpr double I_centre = I_end - mass * (L / 2) * (L / 2);
// Sensor reads straight after a generalized-alpha step against a fresh solve at the committed
// state: without projection the Newton tolerance is all (measured 7.8e-6; bound HIL_READ_TOL);
// with it (the HIL default) the read belongs to the unprojected state (measured 8.7e-4 for the
// reaction, 1.3e-3 for the tip acceleration; bound 4e-3). read_node's acceleration against
// fourth-order differences of its velocity: measured 3.2e-7 (the differences' (h omega)^4 / 30
// for the ringing modes); bound 3e-6.
constexpr double HIL_READ_TOL = 1e-4, HIL_READ_PROJECTED_TOL = 4e-3, NODE_FD_TOL = 3e-6;

template <class SceneT, class Solver>
void solve_at(const SceneT& scene, system::SceneData<SceneT>& data, Solver& solver, const system::State<SceneT>& s) {
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  REQUIRE(solver.solve(scene, data) == Status::ok);
}

}  // namespace

TEST_CASE("JointActuator: a torque on the first joint of a resting rigid two-link chain, every solver") {
  // Absolute link angles, both links along x at rest, no gravity: the double pendulum's mass
  // matrix [[I + m L^2, m L L/2], [m L L/2, I]] times the angular accelerations = [tau, 0].
  const double tau = 2.5;
  const auto scene = scenes::make_pendulum_chain<2, 0>(
      scenes::make_link<0>({}), hana::make_tuple(effects::Gravity{Vector3d::Zero()}, effects::JointActuator<0>{}));
  using SceneT = std::decay_t<decltype(scene)>;
  static_assert(SceneT::num_inputs == 1 && SceneT::num_effects == 2);
  // Without a Gravity of its own, the chain keeps gravity (appended after the effects given).
  using WithGravity = decltype(scenes::make_pendulum_chain<2, 0>(scenes::make_link<0>({}),
                                                                 hana::make_tuple(effects::JointActuator<0>{})));
  static_assert(WithGravity::num_effects == 2 && WithGravity::effect_index<effects::Gravity>() == 1 &&
                WithGravity::effect_index<effects::JointActuator<0>>() == 0);
  Eigen::Matrix2d M;
  M << I_end + mass * L * L, mass * L * L / 2, mass * L * L / 2, I_end;
  const Eigen::Vector2d expected = M.lu().solve(Eigen::Vector2d(tau, 0.0));
  system::SceneData<SceneT> data(scene);
  data.input_of<effects::JointActuator<0>>()[0] = tau;  // by type: the same block as input<1>()
  CHECK(data.inputs[0] == tau);
  const system::State<SceneT> s = scenes::chain_initial_state(scene);
  const auto check = [&](auto solver) {
    solve_at(scene, data, solver, s);
    // The FE mass of the rigid link is the prism's to round-off; 1e-9 covers the solve.
    CHECK(data.v_dot[5] == doctest::Approx(expected[0]).epsilon(1e-9));
    CHECK(data.v_dot[11] == doctest::Approx(expected[1]).epsilon(1e-9));
  };
  check(solvers::CondensedStructured<SceneT>(scene));
  check(solvers::CondensedDense<SceneT>(scene));
  check(solvers::Conventional<SceneT>(scene));
  // Input off: nothing moves.
  data.input<1>()[0] = 0.0;
  solvers::CondensedStructured<SceneT> solver(scene);
  solve_at(scene, data, solver, s);
  CHECK(data.v_dot.norm() == 0.0);
}

TEST_CASE("JointActuator between two free bodies: action and reaction, revolute and prismatic") {
  // Two free rigid links, no gravity, joined at the first link's tip: the actuator's torque (or
  // force) is internal, so the total linear and angular momentum stay zero while the joint moves.
  const body::FlexibleBodyModel<0, double> link = scenes::make_link<0>({});
  const auto check = [&](auto joint, const std::string& name) {
    INFO(name);
    const auto scene = system::make_scene(hana::make_tuple(link, link), hana::make_tuple(joint),
                                          hana::make_tuple(effects::JointActuator<0>{}));
    using SceneT = std::decay_t<decltype(scene)>;
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = system::initial_state(scene);
    s.position(1) = Vector3d(1.0, 0.0, 0.0);
    const system::State<SceneT> s0 = s;
    data.template input<0>()[0] = 3.0;
    integrators::RK4<SceneT> rk(scene);
    for (int i = 0; i < 200; ++i) REQUIRE(rk.step(scene, data, s, 1e-3).status == Status::ok);
    REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
    Vector3d P, Lm;
    system::momentum(scene, data, s.v, P, Lm);
    MESSAGE(name << ": |P| " << P.norm() << ", |L| " << Lm.norm() << " after 0.2 s, body 1 moved "
                 << (s.q - s0.q).norm());
    CHECK(P.norm() <= 1e-9);
    CHECK(Lm.norm() <= 1e-9);
    CHECK((s.q - s0.q).norm() > 1e-3);  // the joint did move
  };
  check(joints::Revolute<0, 1>{1, 0, {}}, "revolute");
  check(joints::Prismatic<0, 1>{1, 0, {}}, "prismatic");
}

TEST_CASE("joint_reaction with the ground as side j: the wrench on the ground") {
  // One rigid link hanging from a pivot declared the other way round (side i the body, side j the
  // ground): the ground carries the link's weight, downward.
  joints::GroundAnchor<double> pivot;
  const auto scene = system::make_scene(hana::make_tuple(scenes::make_link<0>({})),
                                        hana::make_tuple(joints::Revolute<0, joints::ground>{0, 0, pivot}),
                                        hana::make_tuple(effects::Gravity{}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  solvers::CondensedStructured<SceneT> solver(scene);
  system::State<SceneT> s = system::initial_state(scene);
  s.set_rotation(0, Quaternion<double>(AngleAxis<double>(-std::numbers::pi / 2, Vector3d::UnitZ())));
  solve_at(scene, data, solver, s);
  const system::Wrench<double> w = system::joint_reaction<0>(scene, data, data.lambda);
  CHECK(w.force.y() == doctest::Approx(-mass * 9.81).epsilon(1e-9));
  CHECK(w.torque.norm() <= 1e-9 * mass * 9.81);
}

TEST_CASE("NodeLoad: a force and a torque at the tip of a free rigid link, against Newton-Euler") {
  const auto scene = system::make_scene(hana::make_tuple(scenes::make_link<0>({})), hana::make_tuple(),
                                        hana::make_tuple(effects::NodeLoad<0>{1}));
  using SceneT = std::decay_t<decltype(scene)>;
  static_assert(SceneT::num_inputs == 6 && SceneT::nc == 0);
  system::SceneData<SceneT> data(scene);
  solvers::CondensedStructured<SceneT> solver(scene);
  const system::State<SceneT> s = system::initial_state(scene);
  // Force F_y at the tip (x = L): a_c = F/m, alpha = (L/2) F / I_c; the origin (x = 0) moves
  // with a_c - alpha (z x c) = a_c - alpha L/2 y.
  data.input<0>() << 0.0, 3.0, 0.0, 0.0, 0.0, 0.0;
  solve_at(scene, data, solver, s);
  const double alpha_f = (L / 2) * 3.0 / I_centre;
  CHECK(data.v_dot[1] == doctest::Approx(3.0 / mass - alpha_f * L / 2).epsilon(1e-9));
  CHECK(data.v_dot[5] == doctest::Approx(alpha_f).epsilon(1e-9));
  // A pure torque T_z: alpha = T / I_c about the centre, the origin at -alpha L/2 y.
  data.input<0>() << 0.0, 0.0, 0.0, 0.0, 0.0, 0.7;
  solve_at(scene, data, solver, s);
  CHECK(data.v_dot[5] == doctest::Approx(0.7 / I_centre).epsilon(1e-9));
  CHECK(data.v_dot[1] == doctest::Approx(-0.7 / I_centre * L / 2).epsilon(1e-9));
}

TEST_CASE("add_node_wrench: the generalized force does the work of the wrench on a flexible body") {
  // Q . v = F . r_dot_k + T . omega_k for any state and velocity, with r_dot_k, omega_k from the
  // node Jacobians the joints use (finite-difference checked in test_joint_jacobians).
  const body::FlexibleBodyModel<8, double> link = scenes::make_link<8>({});
  const auto scene = system::make_scene(hana::make_tuple(link), hana::make_tuple(), hana::make_tuple());
  using SceneT = std::decay_t<decltype(scene)>;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const system::State<SceneT> s = test::random_state(scene, seed);
    body::FlexibleBodyData<8, double> d = system::body_kinematics_at<0>(s);
    d.f_y.setZero();
    d.f_a.setZero();
    const Vector3d F(0.3 * seed, -1.0, 2.0), T(-0.5, 0.25 * seed, 1.5);
    effects::add_node_wrench(link.nodes[1], d, F, T);
    const double power = d.f_y.dot(s.v.head<6>()) + d.f_a.dot(s.v.tail<8>());
    const system::NodeReading<double> k = system::read_node<0>(scene, s, s.v, 1);
    CHECK(power == doctest::Approx(F.dot(k.velocity) + T.dot(k.angular_velocity)).epsilon(1e-12));
  }
}

TEST_CASE("TimeLoad: the momentum of a free body equals the impulse of a scheduled force, every integrator") {
  // F(t) = F0 sin(w t) along y on a free rigid link from rest: P(T) = F0 (1 - cos w T) / w. The
  // load reads the stage times, so an integrator passing the wrong time would be O(h) off.
  const double F0 = 4.0, w = 3.0, T_end = 1.0;
  const auto load = effects::make_time_load<0>(0, [=](double t, const effects::NodeMotion<double>&) noexcept {
    Vector6d out = Vector6d::Zero();
    out[1] = F0 * std::sin(w * t);
    return out;
  });
  const auto scene = system::make_scene(hana::make_tuple(scenes::make_link<0>({})), hana::make_tuple(),
                                        hana::make_tuple(load));
  using SceneT = std::decay_t<decltype(scene)>;
  static_assert(SceneT::num_inputs == 0);
  const double expected = F0 * (1.0 - std::cos(w * T_end)) / w;
  const auto momentum_y = [&](const system::State<SceneT>& s) {
    system::SceneData<SceneT> d(scene);
    REQUIRE(system::evaluate(scene, d, s.q, s.v) == Status::ok);
    Vector3d P, Lm;
    system::momentum(scene, d, s.v, P, Lm);
    return P.y();
  };
  const auto run = [&](auto integrator, double h, double tol) {
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = system::initial_state(scene);
    const int n = static_cast<int>(std::lround(T_end / h));
    for (int i = 0; i < n; ++i) REQUIRE(integrator.step(scene, data, s, h).status == Status::ok);
    CHECK(s.t == doctest::Approx(T_end));
    CHECK(std::abs(momentum_y(s) - expected) <= tol * expected);
  };
  // RK4 integrates the impulse to O(h^4) (1e-12 here); generalized-alpha to O(h^2):
  // (w h)^2 / 12 relative = 7.5e-7 at 1 ms, so 2e-6. A stage time off by h would cost ~1e-3.
  run(integrators::RK4<SceneT>(scene), 1e-3, 1e-10);
  run(integrators::GeneralizedAlpha<SceneT>(scene), 1e-3, 2e-6);
  integrators::DormandPrince45<SceneT> dp(scene);
  {
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = system::initial_state(scene);
    double h = 1e-2;
    REQUIRE(test::dopri_run_to(scene, data, dp, s, T_end, h).status == Status::ok);
    CHECK(std::abs(momentum_y(s) - expected) <= 1e-6 * expected);
  }
}

TEST_CASE("Joint reactions of a hanging chain carry the weight below each joint") {
  // Ten rigid links hanging straight down at rest: joint k carries (10 - k) m g, upward, with
  // no moment about its pin. Exact equilibrium, so only the solve's rounding remains (1e-9).
  const Vector3d g(0.0, -9.81, 0.0);
  const auto scene = scenes::make_pendulum_chain<10, 0>(scenes::make_link<0>({}), g);
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  solvers::CondensedStructured<SceneT> solver(scene);
  const system::State<SceneT> s = scenes::chain_initial_state(scene, 1.0, -std::numbers::pi / 2);
  solve_at(scene, data, solver, s);
  CHECK(data.v_dot.norm() <= 1e-9);
  static_for<10>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    const system::Wrench<double> w = system::joint_reaction<j>(scene, data, data.lambda);
    INFO("joint " << j);
    CHECK(w.force.y() == doctest::Approx((10 - j) * mass * 9.81).epsilon(1e-9));
    CHECK(std::abs(w.force.x()) + std::abs(w.force.z()) <= 1e-9 * mass * 9.81);
    CHECK(w.torque.norm() <= 1e-9 * mass * 9.81 * L);
    CHECK(w.point.y() == doctest::Approx(-j * L).epsilon(1e-12));
  });
}

TEST_CASE("Joint reactions of a hanging flexible chain after it settles carry the weight below") {
  // Eight ECB modes per link with 30 % modal damping, released hanging at rest and undeformed:
  // its axial and bending modes settle into the static sag within a second; after 1.5 s
  // generalized-alpha's multipliers give the weight below each joint to what the residual motion
  // leaves (measured ~1e-9 relative; bound 1e-6).
  scenes::LinkSpec spec;
  spec.damping_ratio = 0.3;
  const auto scene = scenes::make_pendulum_chain<10, 8>(scenes::make_link<8>(spec));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = scenes::chain_initial_state(scene, 1.0, -std::numbers::pi / 2);
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  for (int i = 0; i < 1500; ++i) REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);  // joint blocks at the end state
  double worst = 0.0;
  static_for<10>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    const system::Wrench<double> w = system::joint_reaction<j>(scene, data, ga.multipliers_at_end());
    worst = std::max(worst, std::abs(w.force.y() / ((10 - j) * mass * 9.81) - 1.0));
  });
  MESSAGE("settled flexible chain: largest relative reaction error " << worst);
  CHECK(worst <= 1e-6);
}

TEST_CASE("An effect left out, or present but null, changes nothing: bit-identical runs") {
  const body::FlexibleBodyModel<8, double> link = scenes::make_link<8>({});
  const auto plain = scenes::make_pendulum_chain<4, 8>(link);
  effects::SpringDamper<0, 3> slack;  // zero stiffness and damping: no force
  slack.node_i = 1;
  slack.node_j = 1;
  const auto loaded = scenes::make_pendulum_chain<4, 8>(
      link, hana::make_tuple(effects::Gravity{}, effects::NodeLoad<3>{1}, effects::JointActuator<0>{}, slack));
  using Plain = std::decay_t<decltype(plain)>;
  using Loaded = std::decay_t<decltype(loaded)>;
  // Compile-time layout: no inputs and no input storage without input effects.
  static_assert(Plain::num_inputs == 0 && Loaded::num_inputs == 7);
  static_assert(Loaded::input_offset(1) == 0 && Loaded::input_offset(2) == 6 && Loaded::input_offset(3) == 7);
  static_assert(decltype(system::SceneData<Plain>::inputs)::SizeAtCompileTime == 0);
  system::SceneData<Plain> dp(plain);
  system::SceneData<Loaded> dl(loaded);
  system::State<Plain> sp = scenes::chain_initial_state(plain);
  system::State<Loaded> sl = scenes::chain_initial_state(loaded);
  integrators::GeneralizedAlpha<Plain> gp(plain);
  integrators::GeneralizedAlpha<Loaded> gl(loaded);
  for (int i = 0; i < 200; ++i) {
    REQUIRE(gp.step(plain, dp, sp, 1e-3).status == Status::ok);
    REQUIRE(gl.step(loaded, dl, sl, 1e-3).status == Status::ok);
  }
  CHECK(sp.q == sl.q);
  CHECK(sp.v == sl.v);
  // And the inputs do act when set.
  dl.input<2>()[0] = 1.0;
  REQUIRE(gl.step(loaded, dl, sl, 1e-3).status == Status::ok);
  REQUIRE(gp.step(plain, dp, sp, 1e-3).status == Status::ok);
  CHECK(sp.v != sl.v);
}

TEST_CASE("SpringDamper: an undamped spring conserves energy, a damped one dissipates it") {
  // A flexible link pinned at the origin, its tip tied to a ground point by a spring, gravity on.
  const body::FlexibleBodyModel<4, double> link = scenes::make_link<4>({});
  effects::SpringDamper<0, joints::ground> spring;
  spring.node_i = 1;
  spring.stiffness = 400.0;
  spring.rest_length = 0.3;
  spring.anchor.point = Vector3d(1.0, 0.5, 0.0);
  // RK4 at 0.1 ms without the projection (which is not energy-neutral), as test_conservation.
  const auto run = [&](double c, double h) {
    effects::SpringDamper<0, joints::ground> sd = spring;
    sd.damping = c;
    const auto scene = scenes::make_pendulum_chain<1, 4>(link, hana::make_tuple(effects::Gravity{}, sd));
    using SceneT = std::decay_t<decltype(scene)>;
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = scenes::chain_initial_state(scene);
    typename integrators::RK4<SceneT>::Options opt;
    opt.project = false;
    integrators::RK4<SceneT> rk(scene, opt);
    double kinetic_max = 0.0, last = 0.0;  // last: E - E0 of the previous step
    bool monotone = true;
    const test::EnergyDrift r = test::energy_drift(
        scene, s, std::lround(0.5 / h), 1, [&](system::State<SceneT>& st) { return rk.step(scene, data, st, h); },
        [&](double de, double kinetic, const system::State<SceneT>&) {  // 0.5 s, every step
          kinetic_max = std::max(kinetic_max, kinetic);
          monotone = monotone && de <= last + 1e-9 * kinetic_max;
          last = de;
        });
    return std::make_tuple(-r.end_error, r.drift() / r.kin_max, r.kin_max, monotone);
  };
  const auto [lost, drift, kinetic_max, monotone_undamped] = run(0.0, 1e-4);
  const auto [lost_half, drift_half, kinetic_max_half, monotone_half] = run(0.0, 5e-5);
  MESSAGE("undamped spring: energy drift / peak kinetic energy " << drift << " at 0.1 ms, " << drift_half
                                                                 << " at 0.05 ms (peak " << kinetic_max << " J)");
  CHECK(drift <= 1e-6);  // as the chain's conservation test (test_conservation)
  // A force that is not the gradient of the potential would leave a drift that does not vanish
  // with h; RK4's own shrinks as h^4 (16x per halving), so at least 8x.
  CHECK(drift_half <= drift / 8);
  const auto [lost_d, drift_d, kinetic_max_d, monotone_damped] = run(5.0, 1e-4);
  MESSAGE("damped spring: energy lost " << lost_d << " J (peak kinetic energy " << kinetic_max_d << " J)");
  CHECK(monotone_damped);
  CHECK(lost_d > 0.05 * kinetic_max_d);
  (void)drift_d;
  (void)lost, (void)monotone_undamped, (void)lost_half, (void)kinetic_max_half, (void)monotone_half;
}

TEST_CASE("Sensors: tip acceleration of a rigid pendulum released horizontally, joint angle and rate") {
  // Released at rest: alpha = m g L/2 / I_end, tip acceleration -alpha L along y.
  const auto scene = scenes::make_pendulum_chain<1, 0>(scenes::make_link<0>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  solvers::CondensedStructured<SceneT> solver(scene);
  system::State<SceneT> s = scenes::chain_initial_state(scene);
  solve_at(scene, data, solver, s);
  const double alpha = mass * 9.81 * L / 2 / I_end;
  const system::NodeReading<double> tip = system::read_node<0>(scene, s, data.v_dot, 1);
  CHECK(tip.position.isApprox(Vector3d(L, 0, 0), 1e-12));
  CHECK(tip.acceleration.y() == doctest::Approx(-alpha * L).epsilon(1e-9));
  CHECK(std::abs(tip.acceleration.x()) <= 1e-9);
  // Angle and rate against the body's own rotation while it swings.
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  for (int i = 0; i < 700; ++i) REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
  const system::JointMotion<double> m = system::revolute_motion<0>(scene, s);
  const Eigen::AngleAxisd aa(s.rotation(0));
  CHECK(m.angle == doctest::Approx(aa.angle() * aa.axis().z()).epsilon(1e-12));
  CHECK(m.rate == doctest::Approx(s.angular_velocity(0).z()).epsilon(1e-12));
  CHECK(m.angle < -0.5);  // it has swung down
}

TEST_CASE("Sensors: joint_reaction read straight after a generalized-alpha step, against a fresh solve at the end state") {
  // The HIL path (examples/hil_loop.cpp): after step() the scene data is not evaluated again;
  // joint_reaction takes the joint and body blocks the step left in `data` (at the committed
  // state) and multipliers_at_end() (Newton's last iterate). That iterate solves the equations at
  // Newton's end state, before the projection:
  // - projection off, that is the committed state: the read equals evaluate + solve there to the
  //   Newton tolerance (rtol 1e-6 on the accelerations);
  // - projection on (the default), the projection then moves q and v by the step's drift, and the
  //   stiff modes (omega^2 up to ~1e8 /s^2 here) turn that shift into a force difference: the read
  //   is the reaction of the unprojected end state, off the fresh one by about 1e-3 (measured).
  // A read one step stale is off by up to 7.2 (the reactions ring with the modes), so a lagged
  // multiplier fails either bound.
  const auto scene = scenes::make_pendulum_chain<3, 4>(scenes::make_link<4>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const auto compare = [&](bool project, double tol) {
    INFO("projection " << std::string(project ? "on" : "off"));
    system::SceneData<SceneT> data(scene), fresh(scene);
    solvers::CondensedStructured<SceneT> solver(scene);
    system::State<SceneT> s = scenes::chain_initial_state(scene);  // released horizontally: the reactions change fast
    typename integrators::GeneralizedAlpha<SceneT>::Options opt;
    opt.project = project;
    integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
    double worst = 0.0, worst_lag = 0.0, worst_acc = 0.0;
    system::Wrench<double> previous[3];
    for (int i = 1; i <= 400; ++i) {
      REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
      solve_at(scene, fresh, solver, s);
      static_for<3>([&](auto jc) {
        constexpr int j = decltype(jc)::value;
        const system::Wrench<double> step_read = system::joint_reaction<j>(scene, data, ga.multipliers_at_end());
        const system::Wrench<double> reference = system::joint_reaction<j>(scene, fresh, fresh.lambda);
        const double scale = reference.force.norm() + reference.torque.norm();
        worst = std::max(worst, ((step_read.force - reference.force).norm() + (step_read.torque - reference.torque).norm() +
                                 (step_read.point - reference.point).norm() * reference.force.norm()) / scale);
        if (i > 1) worst_lag = std::max(worst_lag, (previous[j].force - reference.force).norm() / scale);
        previous[j] = reference;
      });
      // The tip acceleration the HIL loop reads from accelerations_at_end(), likewise.
      const system::NodeReading<double> a_step = system::read_node<2>(scene, s, ga.accelerations_at_end(), 1);
      const system::NodeReading<double> a_fresh = system::read_node<2>(scene, s, fresh.v_dot, 1);
      worst_acc = std::max(worst_acc, (a_step.acceleration - a_fresh.acceleration).norm() / a_fresh.acceleration.norm());
    }
    MESSAGE("projection " << std::string(project ? "on" : "off") << ": reaction read after the step against a fresh solve, largest "
                          << "relative difference " << worst << " (one step's change: up to " << worst_lag
                          << "); tip acceleration " << worst_acc);
    CHECK(worst <= tol);
    CHECK(worst_acc <= tol);
    CHECK(worst_lag > 100 * tol);
  };
  compare(false, HIL_READ_TOL);
  compare(true, HIL_READ_PROJECTED_TOL);
}

TEST_CASE("Sensors: read_node on a moving flexible body, acceleration against differences of its velocity") {
  // The outer link of a two-link chain swings from the horizontal with its modes ringing (its
  // root node has no modal motion, so the start is consistent). Along an RK4 run (no projection:
  // a smooth trajectory) the tip velocity read_node gives is differenced in time (fourth order,
  // error (h omega)^4 / 30 of the fastest ringing mode's share), against the acceleration
  // read_node gives from a fresh solve's v_dot at the same state. The position is checked against
  // r + A (s + Phi a) from the state (test::tip_position).
  const auto scene = scenes::make_pendulum_chain<2, 4>(scenes::make_link<4>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene), fresh(scene);
  solvers::CondensedStructured<SceneT> solver(scene);
  system::State<SceneT> s = scenes::chain_initial_state(scene);
  s.modes<1>() << 2e-3, -1e-3, 5e-4, 2e-4;
  s.modal_velocities<1>() << 0.3, -0.2, 0.1, 0.05;
  typename integrators::RK4<SceneT>::Options opt;
  opt.project = false;
  integrators::RK4<SceneT> rk(scene, opt);
  const double h = std::min(1e-5, 0.5 * rk.step_limit());
  const VectorN<double, SceneT::nv> no_acceleration = VectorN<double, SceneT::nv>::Zero();
  std::vector<Vector3d> velocity, acceleration;
  double worst_position = 0.0;
  for (int i = 0; i <= 4000; ++i) {
    if (i > 0) REQUIRE(rk.step(scene, data, s, h).status == Status::ok);
    solve_at(scene, fresh, solver, s);
    const system::NodeReading<double> r = system::read_node<1>(scene, s, fresh.v_dot, 1);
    worst_position = std::max(worst_position, (r.position - test::tip_position(scene, s)).norm());
    velocity.push_back(system::read_node<1>(scene, s, no_acceleration, 1).velocity);
    acceleration.push_back(r.acceleration);
  }
  double worst = 0.0, elastic = 0.0;
  for (std::size_t n = 2; n + 2 < velocity.size(); n += 50) {
    const Vector3d fd = (-velocity[n + 2] + 8.0 * velocity[n + 1] - 8.0 * velocity[n - 1] + velocity[n - 2]) / (12.0 * h);
    worst = std::max(worst, (fd - acceleration[n]).norm() / acceleration[n].norm());
    elastic = std::max(elastic, acceleration[n].norm());
  }
  MESSAGE("moving flexible tip: read_node acceleration against differences of read_node velocity, largest relative "
          << "difference " << worst << " (largest tip acceleration " << elastic << " m/s^2); position against "
          << "r + A (s + Phi a): " << worst_position << " m");
  CHECK(worst <= NODE_FD_TOL);
  CHECK(worst_position <= 1e-13);  // the same sums in another order, on a 2 m chain
  CHECK(elastic > 100.0);  // the ringing modes dominate (gravity alone gives ~15 m/s^2)
}

// Bad input named, not run (docs/errors.md): node indices of loads and springs checked when the
// scene is built, with the effect, node, body and node count in the message; a sensor on a node the
// body does not have reads NaN; a scaled quaternion and a non-positive or non-finite step get their
// own statuses from every integrator, with the state untouched; a user joint that breaks the
// Ja = Ca [Phi; Psi] contract is refused before any step; singular_matrix names the joint row or
// the body (the solver's failure()).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "flexcond/effects/loads.hpp"
#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/sensors.hpp"
#include "support/check_untouched.hpp"

using namespace flexcond;

TEST_CASE("bad input: loads and springs on nodes a body does not have are refused when the scene is built") {
  namespace hana = boost::hana;
  const body::FlexibleBodyModel<2, double> link = scenes::make_link<2>({});  // two attachment nodes
  REQUIRE(link.num_nodes() == 2);
  const auto chain2 = [&](auto effects) { return scenes::make_pendulum_chain<2, 2>(link, effects); };
  CHECK_THROWS_WITH_AS(chain2(hana::make_tuple(effects::Gravity{}, effects::NodeLoad<0>{6})),
                       "flexcond: effect 1 uses attachment node 6 of body 0, which has 2 nodes", std::invalid_argument);
  CHECK_THROWS_WITH_AS(chain2(hana::make_tuple(effects::NodeLoad<1>{-1})),
                       doctest::Contains("node -1 of body 1"), std::invalid_argument);
  effects::SpringDamper<0, 1> spring;
  spring.node_j = 3;
  CHECK_THROWS_WITH_AS(chain2(hana::make_tuple(spring)),
                       doctest::Contains("effect 0 uses attachment node 3 of body 1"), std::invalid_argument);
  const auto drag = effects::make_time_load<1>(2, [](double, const effects::NodeMotion<double>&) noexcept {
    return Vector6d(Vector6d::Zero());
  });
  CHECK_THROWS_WITH_AS(chain2(hana::make_tuple(drag)),
                       doctest::Contains("node 2 of body 1, which has 2 nodes"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(chain2(hana::make_tuple(effects::NodeLoad<4>{0})),
                       doctest::Contains("effect 0 acts on body 4, but the scene has 2 bodies"), std::invalid_argument);
  // The same effects on nodes that exist are accepted.
  spring.node_j = 1;
  CHECK_NOTHROW(chain2(hana::make_tuple(effects::NodeLoad<1>{1}, spring)));
}

TEST_CASE("bad input: a sensor on a node the body does not have reads NaN") {
  const auto scene = scenes::make_pendulum_chain<2, 2>(scenes::make_link<2>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const system::State<SceneT> s = scenes::chain_initial_state(scene);
  const system::NodeReading<double> ok = system::read_node<1>(scene, s, 1);
  CHECK(ok.position.allFinite());
  for (const int node : {6, -1, 2}) {
    CAPTURE(node);
    const system::NodeReading<double> r = system::read_node<1>(scene, s, node);
    CHECK(r.position.array().isNaN().all());
    CHECK(r.velocity.array().isNaN().all());
    CHECK(r.angular_velocity.array().isNaN().all());
    const system::NodeReading<double> a = system::read_node<1>(scene, s, VectorN<double, SceneT::nv>::Zero(), node);
    CHECK(a.acceleration.array().isNaN().all());
  }
}

TEST_CASE("bad input: a scaled quaternion and a bad step size have their own statuses, the state untouched") {
  // The suite's shared ten-link chain (its integrators are compiled once, support/shared_scenes.hpp).
  const auto scene = scenes::make_pendulum_chain<10, 4>(scenes::make_link<4>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const system::State<SceneT> good = scenes::chain_initial_state(scene);
  system::State<SceneT> scaled = good;
  scaled.q.segment<4>(SceneT::q_offset(1) + 3) *= std::sqrt(2.0);  // |q| = 1.414
  system::SceneData<SceneT> data(scene);
  const auto check_all = [&](const system::State<SceneT>& given, double h, Status expected) {
    integrators::RK4<SceneT> rk4(scene);
    integrators::DormandPrince45<SceneT> dp(scene);
    integrators::GeneralizedAlpha<SceneT> ga(scene);
    system::State<SceneT> a = given, b = given, c = given;
    CHECK(rk4.step(scene, data, a, h).status == expected);
    CHECK(dp.step(scene, data, b, h).status == expected);
    CHECK(ga.step(scene, data, c, h).status == expected);
    test::check_untouched(given, a);
    test::check_untouched(given, b);
    test::check_untouched(given, c);
  };
  check_all(scaled, 1e-5, Status::not_unit_quaternion);
  for (const double h : {-1e-3, 0.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    CAPTURE(h);
    check_all(good, h, Status::invalid_step);
  }
  // A quaternion within round-off of unit length is a unit quaternion.
  system::State<SceneT> rounded = good;
  rounded.q.segment<4>(SceneT::q_offset(1) + 3) *= 1.0 + 1e-12;
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  CHECK(ga.step(scene, data, rounded, 1e-3).status == Status::ok);
}

namespace {
/// A user joint that fills the modal Jacobians Ja but not their factors Ca (a spherical joint at
/// two nodes, written without put_point): the Gram form would read Ca = 0.
template <int BI, int BJ>
struct SphericalWithoutFactors {
  static constexpr int rows = 3, body_i = BI, body_j = BJ;
  using Scalar = double;
  int node_i = 0, node_j = 0;
  joints::GroundAnchor<double> anchor{};
  template <class SI, class SJ, class B>
  void evaluate(const SI& si, const SJ& sj, B& out) const noexcept {
    joints::put_point(out, 0, si.point(), sj.point());
    out.Ca_i.setZero();
    out.Ca_j.setZero();
  }
};
}  // namespace

TEST_CASE("bad input: a joint whose Ja is not Ca [Phi; Psi] is named before any step") {
  namespace hana = boost::hana;
  const body::FlexibleBodyModel<2, double> link = scenes::make_link<2>({});
  const auto scene = system::make_scene(
      hana::make_tuple(link, link),
      hana::make_tuple(joints::Spherical<joints::ground, 0>{0, 0, {}}, SphericalWithoutFactors<0, 1>{1, 0, {}}),
      hana::make_tuple());
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = system::initial_state(scene);
  s.position(1) = Vector3d(1.0, 0.0, 0.0);
  REQUIRE(system::evaluate_kinematics(scene, data, s.q, s.v) == Status::ok);
  CHECK(data.value.cwiseAbs().maxCoeff() < 1e-12);  // assembled: only the factors are wrong
  CHECK(system::first_inconsistent_joint(scene, data) == 1);
  double violation = 0.0;
  int kinematic = 0;
  Eigen::VectorXd c_dot(SceneT::nc);
  CHECK(integrators::check_assembled(scene, data, s, integrators::BasicAssemblyCheck<double>{}, c_dot, violation, kinematic) ==
        Status::inconsistent_joint);
  // The built-in joints hold to it at a deformed, moving state too.
  const auto chain = scenes::make_pendulum_chain<10, 4>(scenes::make_link<4>({}));
  system::SceneData<std::decay_t<decltype(chain)>> chain_data(chain);
  system::State<std::decay_t<decltype(chain)>> x = scenes::chain_initial_state(chain);
  x.q.segment<4>(7).setConstant(1e-3);
  x.v.setConstant(0.1);
  REQUIRE(system::evaluate_kinematics(chain, chain_data, x.q, x.v) == Status::ok);
  CHECK(system::first_inconsistent_joint(chain, chain_data) == -1);
}

TEST_CASE("bad input: singular_matrix names the joint row or the body that made it") {
  namespace hana = boost::hana;
  // The same revolute joint twice: the second's rows depend on the first's.
  body::FlexibleBodyModel<0, double> rigid = scenes::make_link<0>({});
  const auto twice = [](const body::FlexibleBodyModel<0, double>& body) {
    return system::make_scene(hana::make_tuple(body),
                              hana::make_tuple(joints::Revolute<joints::ground, 0>{0, 0, {}},
                                               joints::Revolute<joints::ground, 0>{0, 0, {}}),
                              hana::make_tuple(effects::Gravity{}));
  };
  const auto scene = twice(rigid);
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  integrators::RK4<SceneT> rk4(scene);
  system::State<SceneT> s = system::initial_state(scene);
  const system::State<SceneT> s0 = s;
  CHECK(rk4.step(scene, data, s, 1e-3).status == Status::singular_matrix);
  test::check_untouched(s0, s);
  CHECK(rk4.solver().failure().joint == 1);
  CHECK(rk4.solver().failure().row == 0);
  CHECK(rk4.solver().failure().body == -1);
  // A body whose mass matrix is not positive definite: the body is named.
  rigid.mass = -1.0;
  const auto negative = twice(rigid);
  integrators::RK4<SceneT> rk4_negative(negative);
  CHECK(rk4_negative.step(negative, data, s, 1e-3).status == Status::singular_matrix);
  CHECK(rk4_negative.solver().failure().body == 0);
  CHECK(rk4_negative.solver().failure().joint == -1);
}

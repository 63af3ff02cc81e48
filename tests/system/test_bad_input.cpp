// Bad input named, not run (docs/errors.md): node indices of loads and springs checked when the
// scene is built, with the effect, node, body and node count in the message; a sensor on a node the
// body does not have reads NaN; a scaled quaternion and a non-positive or non-finite step get their
// own statuses from every integrator, with the state untouched.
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

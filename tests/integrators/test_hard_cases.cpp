// Hard cases for the integrators (issue "[3/7] integration and stability", partial): the
// conservative ten-link chain over 10 s, a chain released from its singular straight-down
// position, extreme mode counts, and non-finite input.
#include <doctest/doctest.h>

#include <limits>

#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/energy.hpp"
#include "support/energy.hpp"

#include "support/solver_list.hpp"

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
  long steps = 0, rejected = 0;
  while (s.t < 10.0) {
    const auto rep = dp.step(scene, data, s, std::min(h, 10.0 - s.t));
    REQUIRE(rep.status == Status::ok);
    h = rep.h_next;
    rejected += rep.rejected;
    if (++steps % 100 == 0) {
      double kin = 0.0;
      drift = std::max(drift, std::abs(test::total_energy(scene, data, s, &kin) - e0));
      kin_max = std::max(kin_max, kin);
    }
  }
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
  const double e0 = test::total_energy(scene, data, s);
  double worst = 0.0, gain = 0.0, loss = 0.0, kin_max = 0.0;
  for (int i = 0; i < 50000; ++i) {
    const integrators::StepReport rep = rk4.step(scene, data, s, 2e-4);
    REQUIRE(rep.status == Status::ok);
    worst = std::max(worst, rep.constraint_violation);
    if (i % 500 == 0) {
      double kin = 0.0;
      const double de = test::total_energy(scene, data, s, &kin) - e0;
      gain = std::max(gain, de);
      loss = std::max(loss, -de);
      kin_max = std::max(kin_max, kin);
    }
  }
  MESSAGE("RK4 h = 2e-4 + projection, 10 s: max violation " << worst << " m; energy gain / peak T " << gain / kin_max
                                                             << ", loss / peak T " << loss / kin_max);
  CHECK(worst <= 1e-9);
  // RK4 damps the fast modes near h omega ~ 1 and the projection removes constraint-violating
  // energy: energy may leave the system (measured and reported) but must never be created.
  CHECK(gain / kin_max <= 1e-6);
}

TEST_CASE("hard case 3: chain hanging straight down (singular configuration), tiny perturbation") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = system::initial_state(scene);
  const Eigen::Quaterniond down(Eigen::AngleAxisd(-M_PI / 2, Vector3d::UnitZ()));
  for (int b = 0; b < 10; ++b) {
    s.q.segment<3>(SceneT::q_offset(b)) = Vector3d(0.0, -b, 0.0);
    s.q.segment<4>(SceneT::q_offset(b) + 3) << down.w(), down.x(), down.y(), down.z();
  }
  s.v[SceneT::v_offset(9) + 5] = 1e-6;  // last link nudged
  integrators::RK4<SceneT> rk4(scene);
  const double e0 = test::total_energy(scene, data, s);
  for (int i = 0; i < 5000; ++i) REQUIRE(rk4.step(scene, data, s, 2e-4).status == Status::ok);
  CHECK(s.q.allFinite());
  // Hanging at rest is the energy minimum: the perturbation can only trade energy, not create it.
  CHECK(std::abs(test::total_energy(scene, data, s) - e0) <= 1e-6 * std::abs(e0));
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

TEST_CASE("hard case 8: non-finite input state returns a status and leaves the state untouched") {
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
    CHECK(s.t == before.t);
    CHECK(s.q.cwiseEqual(before.q).count() + s.q.array().isNaN().count() == s.q.size());
    CHECK(s.v.cwiseEqual(before.v).count() + s.v.array().isNaN().count() == s.v.size());
  }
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

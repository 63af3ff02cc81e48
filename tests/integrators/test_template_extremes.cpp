// Extremes of the template parameters (hard case 7): 64 modes per body and a 100-body chain
// compile and run on the implicit integrator at 1 ms, and the solvers still agree there.
#include <doctest/doctest.h>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "support/solver_agreement.hpp"

using namespace flexcond;

namespace {
template <class SceneT>
void run_implicit(const SceneT& scene, system::State<SceneT>& s, int steps) {
  system::SceneData<SceneT> data(scene);
  typename integrators::GeneralizedAlpha<SceneT>::Options opt;
  opt.rho_inf = 0.8;
  integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
  for (int i = 0; i < steps; ++i) REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
  CHECK(s.q.allFinite());
  CHECK(s.v.allFinite());
}
}  // namespace

TEST_CASE("NM = 64: a two-link chain runs at 1 ms, explicit RK4 is refused at that step") {
  const auto link = scenes::make_link<64>({});
  const auto scene = scenes::make_pendulum_chain<2, 64>(link);
  using SceneT = std::decay_t<decltype(scene)>;
  system::State s = scenes::chain_initial_state(scene);
  CHECK(test::solver_disagreement(scene, s) < 1e-9);
  integrators::RK4<SceneT> rk4(scene);
  MESSAGE("NM = 64: highest mode " << std::sqrt(link.omega2[63]) << " rad/s, RK4 step limit " << rk4.step_limit() << " s");
  system::SceneData<SceneT> data(scene);
  CHECK(rk4.step(scene, data, s, 1e-3).status == Status::step_unstable);
  run_implicit(scene, s, 500);
  // Half a second of a 2 m double pendulum from the horizontal: the elbow has swung down.
  CHECK(s.q[SceneT::q_offset(1) + 1] < -0.3);
}

TEST_CASE("100 bodies: a 100-link chain (2 modes each) runs at 1 ms and the solvers agree") {
  constexpr int N = 100, NM = 2;
  const auto scene = scenes::make_pendulum_chain<N, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  static_assert(SceneT::nv == N * (6 + NM) && SceneT::nc == 5 * N);
  system::State s = scenes::chain_initial_state(scene);
  CHECK(test::solver_disagreement(scene, s) < 1e-9);
  run_implicit(scene, s, 100);
  // 0.1 s of free fall for the far links: y ~ -g t^2 / 2 = -0.049 m.
  CHECK(s.q[SceneT::q_offset(N - 1) + 1] == doctest::Approx(-0.049).epsilon(0.05));
}

TEST_CASE("NM = 0 and NM = 1, one body each: the implicit path runs") {
  const auto rigid = scenes::make_pendulum_chain<1, 0>(scenes::make_link<0>({}));
  const auto one = scenes::make_pendulum_chain<1, 1>(scenes::make_link<1>({}));
  system::State s0 = scenes::chain_initial_state(rigid);
  system::State s1 = scenes::chain_initial_state(one);
  run_implicit(rigid, s0, 200);
  run_implicit(one, s1, 200);
  // 0.2 s from the horizontal: the flexible link swings like the rigid one (its deformation
  // changes the angle by ~1e-4).
  CHECK((s0.q.segment<4>(3) - s1.q.segment<4>(3)).norm() < 1e-3);
  CHECK(s0.q[3] < 0.99);  // and it has swung
}

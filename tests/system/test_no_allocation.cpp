// The per-step path allocates nothing: every operator new in this program is counted, and
// Eigen's own allocations are forbidden while steps of each integrator and solver run.
#define EIGEN_RUNTIME_NO_MALLOC
#include <doctest/doctest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "support/check_untouched.hpp"
#include "support/placement.hpp"
#include "support/solver_list.hpp"
#include "support/four_bar.hpp"

namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {  // NOLINT: counting replacement
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;  // paired with free() below
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace flexcond;

namespace {
/// Heap allocations during 10 steps after one warm-up step (0 expected); st: the last status.
template <class SceneT, class Integrator>
long step_allocations(const SceneT& scene, Integrator& integrator, system::State<SceneT> s, double h, Status& st) {
  system::SceneData<SceneT> data(scene);
  REQUIRE(integrator.step(scene, data, s, h).status == Status::ok);  // warm-up outside the check
  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  st = Status::ok;
  for (int i = 0; i < 10 && st == Status::ok; ++i) st = integrator.step(scene, data, s, h).status;
  const long allocated = g_allocations.load() - before;  // read before doctest itself allocates
  Eigen::internal::set_is_malloc_allowed(true);
  return allocated;
}
}  // namespace

TEST_CASE("no heap allocation in a step: every integrator and solver, projection and Baumgarte on") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const system::State s0 = scenes::chain_initial_state(scene);
  test::for_each_solver<SceneT>([&](auto tag) {
    using Solver = typename decltype(tag)::type;
    INFO("solver " << Solver::name);
    Status st = Status::ok;
    typename integrators::RK4<SceneT, Solver>::Options ro;
    ro.baumgarte = {10.0, 10.0};
    integrators::RK4<SceneT, Solver> rk4(scene, ro);
    CHECK(step_allocations(scene, rk4, s0, 1e-4, st) == 0);
    CHECK(st == Status::ok);
    for (const stabilization::ProjectionMasses masses : {stabilization::ProjectionMasses::held, stabilization::ProjectionMasses::fresh}) {
      typename integrators::GeneralizedAlpha<SceneT, Solver>::Options go;
      go.baumgarte = {10.0, 10.0};
      go.projection_masses = masses;
      integrators::GeneralizedAlpha<SceneT, Solver> ga(scene, go);
      CHECK(step_allocations(scene, ga, s0, 1e-3, st) == 0);
      CHECK(st == Status::ok);
    }
    typename integrators::DormandPrince45<SceneT, Solver>::Options po;
    po.project = true;
    po.baumgarte = {10.0, 10.0};
    integrators::DormandPrince45<SceneT, Solver> dp(scene, po);
    CHECK(step_allocations(scene, dp, s0, 1e-4, st) == 0);
    CHECK(st == Status::ok);
  });
}

TEST_CASE("no heap allocation in a step: closed loop with spherical joints (loop closure eliminated last)") {
  constexpr int NM = 4;
  const auto loop = test::rssr_four_bar(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(loop)>;
  system::State s = test::four_bar_square(loop);
  integrators::GeneralizedAlpha<SceneT> ga(loop);
  Status st = Status::ok;
  CHECK(step_allocations(loop, ga, s, 1e-3, st) == 0);
  CHECK(st == Status::ok);
}

TEST_CASE("a failed step leaves the caller's state untouched") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<3, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  s.v[4] = std::numeric_limits<double>::quiet_NaN();
  const system::State before = s;
  integrators::RK4<SceneT> rk4(scene);
  CHECK(rk4.step(scene, data, s, 1e-4).status == Status::non_finite);
  test::check_untouched(before, s);  // bitwise, the NaN entry included
  CHECK(rk4.step(scene, data, s, -1.0).status == Status::step_too_small);
  test::check_untouched(before, s);
}

// The per-step path allocates nothing: every operator new in this program is counted, and
// Eigen's own allocations are forbidden while a step of each solver runs.
#define EIGEN_RUNTIME_NO_MALLOC
#include <doctest/doctest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"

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

TEST_CASE("no heap allocation in a step, for every solver, with projection") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  for (solvers::Solver sv : {solvers::Solver::conventional, solvers::Solver::condensed_dense,
                             solvers::Solver::condensed_structured}) {
    system::SceneData<SceneT> data(scene);
    system::State s = scenes::chain_initial_state(scene);
    typename integrators::RK4<SceneT>::Options opt;
    opt.solver = sv;
    integrators::RK4<SceneT> rk4(scene, opt);
    REQUIRE(rk4.step(scene, data, s, 1e-4).status == Status::ok);  // warm-up outside the check
    const long before = g_allocations.load();
    Eigen::internal::set_is_malloc_allowed(false);
    Status st = Status::ok;
    for (int i = 0; i < 10 && st == Status::ok; ++i) st = rk4.step(scene, data, s, 1e-4).status;
    const long allocated = g_allocations.load() - before;  // read before doctest itself allocates
    Eigen::internal::set_is_malloc_allowed(true);
    INFO("solver " << std::string(solvers::to_string(sv)));
    CHECK(st == Status::ok);
    CHECK(allocated == 0);
  }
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
  CHECK(s.t == before.t);
  CHECK(s.q == before.q);
  CHECK(s.v.hasNaN());
  CHECK(rk4.step(scene, data, s, -1.0).status == Status::step_too_small);
}

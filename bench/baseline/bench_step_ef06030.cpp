// The "before" side of docs/performance.md: the step benchmarks of bench/bench_step.cpp written
// against the API of main as it landed before the compile-time sized step (commit ef06030), with
// the same benchmark names, the same moving state and the same flags (-march=native), so the two
// binaries run side by side in one session. Built by scripts/bench_baseline.sh in a worktree of
// ef06030; not part of the project's build.
#include <benchmark/benchmark.h>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/evaluate.hpp"

using namespace flexcond;

namespace {
template <int N, int NM>
auto chain() { return scenes::make_pendulum_chain<N, NM>(scenes::make_link<NM>({})); }

template <class SceneT>
system::State moving_state(const SceneT& scene) {
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  for (int i = 0; i < 300; ++i) ga.step(scene, data, s, 1e-3);
  return s;
}
}  // namespace

template <int N, int NM>
static void BM_evaluate(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  const system::State s = moving_state(scene);
  for (auto _ : bs) {
    system::evaluate(scene, data, s.q, s.v);
    benchmark::DoNotOptimize(data.v_dot.data());
  }
}

template <int N, int NM, solvers::Solver S>
static void BM_evaluate_solve(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  const system::State s = moving_state(scene);
  for (auto _ : bs) {
    system::evaluate(scene, data, s.q, s.v);
    benchmark::DoNotOptimize(solvers::solve(scene, data, S));
    benchmark::DoNotOptimize(data.v_dot.data());
  }
}

template <int N, int NM>
static void BM_genalpha_step(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  const system::State s0 = moving_state(scene);
  system::State s = s0;
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  long iters = 0, steps = 0;
  int since_restart = 0;
  for (auto _ : bs) {
    if (++since_restart > 1000) {  // as bench/bench_common.hpp: time t = 0.3 ... 1.3 s only
      bs.PauseTiming();
      s = s0;
      since_restart = 1;
      bs.ResumeTiming();
    }
    const integrators::StepReport r = ga.step(scene, data, s, 1e-3);
    iters += r.iterations;
    ++steps;
    if (r.status != Status::ok) bs.SkipWithError("step failed");
  }
  bs.counters["iterations"] = double(iters) / double(steps);
}

template <int N, int NM>
static void BM_rk4_step(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = moving_state(scene);
  typename integrators::RK4<SceneT>::Options o;
  o.check_stability = false;
  integrators::RK4<SceneT> rk4(scene, o);
  for (auto _ : bs) {
    const integrators::StepReport r = rk4.step(scene, data, s, 2e-5);
    if (r.status != Status::ok) bs.SkipWithError("step failed");
  }
}

using solvers::Solver;
// ef06030 instantiates make_link for NM 0, 1, 2, 4, 8, 16, 64 (no 32).
#define FC_NM(NM)                                                            \
  BENCHMARK(BM_evaluate<10, NM>);                                            \
  BENCHMARK(BM_evaluate_solve<10, NM, Solver::conventional>);                \
  BENCHMARK(BM_evaluate_solve<10, NM, Solver::condensed_dense>);             \
  BENCHMARK(BM_evaluate_solve<10, NM, Solver::condensed_structured>);        \
  BENCHMARK(BM_genalpha_step<10, NM>);                                       \
  BENCHMARK(BM_rk4_step<10, NM>);
FC_NM(0)
FC_NM(4)
FC_NM(8)
FC_NM(16)
BENCHMARK(BM_evaluate_solve<1, 8, Solver::condensed_structured>);
BENCHMARK(BM_evaluate_solve<30, 8, Solver::condensed_structured>);
BENCHMARK(BM_evaluate_solve<100, 8, Solver::condensed_structured>);
BENCHMARK(BM_genalpha_step<1, 8>);
BENCHMARK(BM_genalpha_step<30, 8>);
BENCHMARK(BM_genalpha_step<100, 8>);

BENCHMARK_MAIN();

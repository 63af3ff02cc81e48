// One acceleration solve (evaluate + solve) of the ten-link chain per solver and mode count,
// side by side in one run: the seed's Fig. 2 (cost versus modes). Report medians:
//   ./build/release/bench/bench_step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/evaluate.hpp"

using namespace flexcond;

template <int NM, solvers::Solver S>
static void BM_solve(benchmark::State& bs) {
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  s.v.setConstant(0.1);
  for (auto _ : bs) {
    system::evaluate(scene, data, s.q, s.v);
    benchmark::DoNotOptimize(solvers::solve(scene, data, S));
    benchmark::DoNotOptimize(data.v_dot.data());
  }
}

#define FLEXCOND_BENCH(NM)                                                   \
  BENCHMARK(BM_solve<NM, solvers::Solver::conventional>);                   \
  BENCHMARK(BM_solve<NM, solvers::Solver::condensed_dense>);                \
  BENCHMARK(BM_solve<NM, solvers::Solver::condensed_structured>);
FLEXCOND_BENCH(2)
FLEXCOND_BENCH(4)
FLEXCOND_BENCH(8)
FLEXCOND_BENCH(16)

BENCHMARK_MAIN();

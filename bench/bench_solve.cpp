// One evaluation, and one evaluation + solve per solver, of the ten-link pendulum versus the mode
// count: the seed's Fig. 2 (cost versus modes). Part of bench_step (bench/CMakeLists.txt).
#include "bench_common.hpp"

using namespace flexcond;
using bench::chain;

template <int N, int NM>
static void BM_evaluate(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  const system::State s = bench::moving_state(scene);
  for (auto _ : bs) benchmark::DoNotOptimize(system::evaluate(scene, data, s.q, s.v));
  bench::report_flops(bs, bench::evaluate_flops<SceneT>());
}

template <int N, int NM, template <class> class SolverT>
static void BM_evaluate_solve(benchmark::State& bs) { bench::evaluate_solve<N, NM, SolverT>(bs); }

#define FC_NM(NM)                                                          \
  BENCHMARK(BM_evaluate<10, NM>);                                          \
  BENCHMARK(BM_evaluate_solve<10, NM, solvers::Conventional>);             \
  BENCHMARK(BM_evaluate_solve<10, NM, solvers::CondensedDense>);           \
  BENCHMARK(BM_evaluate_solve<10, NM, solvers::CondensedStructured>);
FC_NM(0)
FC_NM(4)
FC_NM(8)
FC_NM(16)
FC_NM(32)

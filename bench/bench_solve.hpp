#pragma once
// One evaluation, and one evaluation + solve per solver, of the ten-link pendulum versus the mode
// count (0 ... 64): the seed's Fig. 2 (cost versus modes). Registered by mode count in
// bench_solve_*.cpp, one unit per group so no unit of bench_step takes minutes to compile.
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

/// The structured solve alone (factor + substitute at one evaluated state) in a given form of the
/// body condensation: the cost per mode count of the direct and the Gram form (body_condensation.hpp).
template <int NM, solvers::CondensationForm F>
static void BM_structured_solve_form(benchmark::State& bs) {
  const auto scene = chain<10, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  solvers::CondensedStructured<SceneT, F> solver(scene);
  const system::State s = bench::moving_state(scene);
  system::evaluate(scene, data, s.q, s.v);
  for (auto _ : bs) benchmark::DoNotOptimize(solver.solve(scene, data));
  bench::report_flops(bs, bench::structured_factor_flops<SceneT, F>() + bench::structured_substitute_flops<SceneT, F>());
}

#define FC_NM(NM)                                                                                   \
  BENCHMARK(BM_evaluate<10, NM>);                                                                   \
  BENCHMARK(BM_evaluate_solve<10, NM, solvers::Conventional>);                                      \
  BENCHMARK(BM_evaluate_solve<10, NM, solvers::ConventionalSparse>);                                \
  BENCHMARK(BM_evaluate_solve<10, NM, solvers::CondensedDense>);                                    \
  BENCHMARK(BM_evaluate_solve<10, NM, solvers::CondensedStructured>);

#define FC_FORM(NM)                                                                                 \
  BENCHMARK(BM_structured_solve_form<NM, solvers::CondensationForm::direct>);                       \
  BENCHMARK(BM_structured_solve_form<NM, solvers::CondensationForm::gram>);

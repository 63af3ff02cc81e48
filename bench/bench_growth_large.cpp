// Growth with the body count at 8 modes per link, N = 100 and 200: evaluation + structured solve,
// the generalized-alpha step and the real-time scheme's, at 200 links also with a copy of the link
// model in every link against the one shared model (its own unit: a 200-body scene is the slowest
// to compile, see docs/results.md; the conventional solves stop at 50 links, bench_growth.cpp).
// Part of bench_step.
#include "bench_common.hpp"

using namespace flexcond;

template <int N, int NM, template <class> class SolverT>
static void BM_evaluate_solve(benchmark::State& bs) { bench::evaluate_solve<N, NM, SolverT>(bs); }
template <int N, int NM>
static void BM_genalpha_step(benchmark::State& bs) { bench::genalpha_step<N, NM>(bs); }
template <int N, int NM>
static void BM_realtime_step(benchmark::State& bs) { bench::realtime_step<N, NM>(bs); }
template <int N, int NM>
static void BM_realtime_step_copies(benchmark::State& bs) { bench::realtime_step_copies<N, NM>(bs); }

BENCHMARK(BM_evaluate_solve<100, 8, solvers::CondensedStructured>);
BENCHMARK(BM_genalpha_step<100, 8>);
BENCHMARK(BM_realtime_step<100, 8>);
BENCHMARK(BM_evaluate_solve<200, 8, solvers::CondensedStructured>);
BENCHMARK(BM_genalpha_step<200, 8>);
BENCHMARK(BM_realtime_step<200, 8>);
// The links' model shared (above, the default) against a copy in every link.
BENCHMARK(BM_realtime_step_copies<200, 8>);

// Growth with the body count at 8 modes per link: the structured solve and the generalized-alpha
// step for chains of 1, 30 and 100 links (10 links: bench_solve.cpp, bench_integrators.cpp). Part
// of bench_step (bench/CMakeLists.txt).
#include "bench_common.hpp"

using namespace flexcond;

template <int N, int NM, template <class> class SolverT>
static void BM_evaluate_solve(benchmark::State& bs) { bench::evaluate_solve<N, NM, SolverT>(bs); }
template <int N, int NM>
static void BM_genalpha_step(benchmark::State& bs) { bench::genalpha_step<N, NM>(bs); }

BENCHMARK(BM_evaluate_solve<1, 8, solvers::CondensedStructured>);
BENCHMARK(BM_evaluate_solve<30, 8, solvers::CondensedStructured>);
BENCHMARK(BM_evaluate_solve<100, 8, solvers::CondensedStructured>);
BENCHMARK(BM_genalpha_step<1, 8>);
BENCHMARK(BM_genalpha_step<30, 8>);
BENCHMARK(BM_genalpha_step<100, 8>);

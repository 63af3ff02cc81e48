// Growth with the body count at 8 modes per link, N = 1 ... 50 (10 links: bench_solve.cpp,
// bench_integrators.cpp; 100 and 200: bench_growth_large.cpp): evaluation + structured solve,
// evaluation + sparse LU of the augmented system (the strong conventional baseline), the dense
// conventional solve, the generalized-alpha step and its real-time scheme. Part of bench_step.
#include "bench_common.hpp"

using namespace flexcond;

template <int N, int NM, template <class> class SolverT>
static void BM_evaluate_solve(benchmark::State& bs) { bench::evaluate_solve<N, NM, SolverT>(bs); }
template <int N, int NM>
static void BM_genalpha_step(benchmark::State& bs) { bench::genalpha_step<N, NM>(bs); }
template <int N, int NM>
static void BM_realtime_step(benchmark::State& bs) { bench::realtime_step<N, NM>(bs); }

#define FC_GROWTH(N)                                                   \
  BENCHMARK(BM_evaluate_solve<N, 8, solvers::CondensedStructured>);    \
  BENCHMARK(BM_evaluate_solve<N, 8, solvers::ConventionalSparse>);     \
  BENCHMARK(BM_genalpha_step<N, 8>);                                   \
  BENCHMARK(BM_realtime_step<N, 8>);
#define FC_GROWTH_DENSE(N) BENCHMARK(BM_evaluate_solve<N, 8, solvers::Conventional>);
FC_GROWTH(1)
FC_GROWTH(2)
FC_GROWTH(5)
FC_GROWTH(20)
FC_GROWTH(50)
FC_GROWTH_DENSE(1)
FC_GROWTH_DENSE(2)
FC_GROWTH_DENSE(5)
FC_GROWTH_DENSE(20)
FC_GROWTH_DENSE(50)

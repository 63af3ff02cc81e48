// Step benchmarks of flexcond, side by side in one run (bench_solve.cpp, bench_integrators.cpp,
// bench_growth.cpp): medians of repetitions, JSON. scripts/bench.sh runs them as
//   bench_step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//              --benchmark_out=results/bench_step.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();

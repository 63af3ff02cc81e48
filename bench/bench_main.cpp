// Step benchmarks of flexcond, side by side in one run (bench_solve.cpp, bench_integrators.cpp,
// bench_growth.cpp, bench_effects.cpp, bench_scalar.cpp): medians of repetitions, JSON.
// scripts/bench.sh runs them as
//   bench_step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//              --benchmark_out=results/bench_step.json --benchmark_out_format=json
// They run on a thread with a 256 MiB stack (big_stack.hpp).
#include <benchmark/benchmark.h>

#include "big_stack.hpp"

int main(int argc, char** argv) {
  int rc = 0;
  auto run = [&] {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
      rc = 1;
      return;
    }
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  };
  return flexcond::bench::run_with_stack(std::size_t(256) << 20, run) ? rc : 1;
}

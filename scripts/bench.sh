#!/usr/bin/env bash
# Build the benchmarks (Release, -march=native as run.sh) and run the step benchmarks, medians of
# repetitions, JSON to results/bench_step.json. Extra arguments go to Google Benchmark, e.g.
#   scripts/bench.sh --benchmark_filter='genalpha'
source "$(dirname "$0")/common.sh"
flexcond_install_deps
cd "$FLEXCOND_ROOT"
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DFLEXCOND_BUILD_TESTS=OFF -DFLEXCOND_BUILD_BENCH=ON \
  -DFLEXCOND_NATIVE=ON $(flexcond_cmake_args build/release) >/dev/null
start=$(date +%s)
cmake --build build/release -j "$FLEXCOND_JOBS" --target bench_step
echo "flexcond: bench build $(( $(date +%s) - start )) s"
mkdir -p results
./build/release/bench/bench_step --benchmark_repetitions=5 --benchmark_min_time=0.2 \
  --benchmark_report_aggregates_only=true --benchmark_out=results/bench_step.json \
  --benchmark_out_format=json "$@"

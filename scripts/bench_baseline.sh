#!/usr/bin/env bash
# Build the "before" benchmarks of docs/performance.md: main as it landed before the compile-time
# sized step (ef06030), in a worktree under build/, with bench/baseline/bench_step_ef06030.cpp as
# its bench_step and the same flags as scripts/bench.sh (Release, -march=native). Then run it
# with the same Google Benchmark arguments into results/bench_step_ef06030.json.
#   scripts/bench_baseline.sh [--benchmark_filter=...]
source "$(dirname "$0")/common.sh"
flexcond_install_deps
cd "$FLEXCOND_ROOT"
base=build/baseline-ef06030
if [ ! -d "$base/src" ]; then
  mkdir -p "$base"
  git worktree add --detach "$base/src" ef06030 >/dev/null
fi
cp bench/baseline/bench_step_ef06030.cpp "$base/src/bench/bench_step.cpp"
cmake -S "$base/src" -B "$base/build" -DCMAKE_BUILD_TYPE=Release -DFLEXCOND_BUILD_TESTS=OFF \
  -DFLEXCOND_BUILD_EXAMPLES=OFF -DFLEXCOND_BUILD_BENCH=ON -DCMAKE_CXX_FLAGS="-march=native -Wno-maybe-uninitialized -Wno-uninitialized" \
  $(flexcond_cmake_args "$base/build") >/dev/null
cmake --build "$base/build" -j "$FLEXCOND_JOBS" --target bench_step
mkdir -p results
"$base/build/bench/bench_step" --benchmark_repetitions=5 --benchmark_min_time=0.2 \
  --benchmark_report_aggregates_only=true --benchmark_out=results/bench_step_ef06030.json \
  --benchmark_out_format=json "$@"

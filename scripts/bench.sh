#!/usr/bin/env bash
# Every measured figure of docs/results.md, on this machine: builds the benchmarks (Release,
# -march=native as run.sh), then runs
#   1. the step benchmarks (bench_step: Fig. 2, growth, integrators, effects, float/double),
#      medians of 5 repetitions, JSON to results/bench_step.json;
#   2. the accuracy-versus-time study (accuracy_vs_time: results/accuracy_*.csv) and, beside it on
#      the other core, the compile-time benchmark (scripts/compile_bench.sh: results/compile_times.csv);
#   3. the per-step latency of generalized-alpha (step_latency: median, p99, p99.9, worst of 1e5
#      steps, default, capped and real-time scheme; results/step_latency.txt) and a step's parts
#      (step_parts: results/step_parts.txt);
#   4. the ten-link pendulum, conventional against condensed (the seed's Fig. 1);
# and makes the tables (results/results_tables.md) and the PNGs in results/. Benchmarks are pinned
# to one core when taskset is there. Extra arguments go to bench_step, e.g.
#   scripts/bench.sh --benchmark_filter='genalpha'
# FLEXCOND_BENCH_PARTS="step study compile latency fig1" chooses the parts (default: all).
source "$(dirname "$0")/common.sh"
flexcond_install_deps python3 time
cd "$FLEXCOND_ROOT"
parts="${FLEXCOND_BENCH_PARTS:-step study compile latency fig1}"
t0=$(date +%s)
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DFLEXCOND_BUILD_TESTS=OFF -DFLEXCOND_BUILD_BENCH=ON \
  -DFLEXCOND_NATIVE=ON $(flexcond_cmake_args build/release) >/dev/null
targets=()
[[ $parts == *step* ]] && targets+=(bench_step)
[[ $parts == *study* ]] && targets+=(accuracy_vs_time)
[[ $parts == *latency* ]] && targets+=(step_latency step_parts)
[[ $parts == *fig1* ]] && targets+=(ten_body_pendulum)
[ ${#targets[@]} -gt 0 ] && cmake --build build/release -j "$FLEXCOND_JOBS" --target "${targets[@]}"
echo "flexcond: bench build $(( $(date +%s) - t0 )) s"
mkdir -p results
pin=()
if command -v taskset >/dev/null 2>&1 && [ "$(nproc)" -ge 2 ]; then pin=(taskset -c 1); fi
if [[ $parts == *step* ]]; then
  t=$(date +%s)
  "${pin[@]}" ./build/release/bench/bench_step --benchmark_repetitions=5 --benchmark_min_time=0.1 \
    --benchmark_report_aggregates_only=true --benchmark_out=results/bench_step.json \
    --benchmark_out_format=json "$@" > results/bench_step.txt
  echo "flexcond: step benchmarks $(( $(date +%s) - t )) s (results/bench_step.json)"
  python3 scripts/results_tables.py > /dev/null
fi
# The study (single-threaded) and the compile benchmark run side by side, one core each.
core_study=() core_compile=()
if [ ${#pin[@]} -gt 0 ]; then core_study=(taskset -c 0); core_compile=(taskset -c 1); fi
if [[ $parts == *study* ]]; then
  t=$(date +%s)
  ( "${core_study[@]}" ./build/release/bench/accuracy_vs_time > results/accuracy_vs_time.txt
    echo "flexcond: accuracy study $(( $(date +%s) - t )) s (results/accuracy_vs_time.csv)" ) &
  study_pid=$!
  trap 'kill "$study_pid" 2>/dev/null || true' EXIT  # a failed compile benchmark stops the study too
fi
if [[ $parts == *compile* ]]; then
  t=$(date +%s)
  "${core_compile[@]}" scripts/compile_bench.sh
  echo "flexcond: compile benchmark $(( $(date +%s) - t )) s (results/compile_times.csv)"
fi
if [[ $parts == *study* ]]; then
  wait "$study_pid"
  gnuplot scripts/plot_accuracy.gp
fi
if [[ $parts == *latency* ]]; then
  t=$(date +%s)
  "${pin[@]}" ./build/release/bench/step_latency > results/step_latency.txt
  "${pin[@]}" ./build/release/bench/step_parts > results/step_parts.txt
  echo "flexcond: step latency and parts $(( $(date +%s) - t )) s (results/step_latency.txt, step_parts.txt)"
fi
if [[ $parts == *fig1* ]]; then
  ./build/release/examples/ten_body_pendulum > results/ten_body_pendulum.txt
  gnuplot scripts/plot_pendulum.gp
fi
# A part that did not run leaves its CSV missing: that plot fails with a message, the others are made.
if [[ $parts == *step* || $parts == *compile* ]]; then gnuplot scripts/plot_results.gp || true; fi
echo "flexcond: bench.sh done in $(( $(date +%s) - t0 )) s; figures in results/*.png"

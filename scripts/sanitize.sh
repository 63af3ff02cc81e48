#!/usr/bin/env bash
# The sanitizer tier: clang-14 under AddressSanitizer and UndefinedBehaviorSanitizer (every check,
# the first report fails the test), warnings as errors, and a bounded libFuzzer run of each
# reader's fuzz target (tests/fuzz). The allocation-count tests replace malloc and are left to
# scripts/test.sh; so is the install test, which builds a consumer with the system compiler.
#   scripts/sanitize.sh              # the whole suite (build/sanitize)
#   scripts/sanitize.sh --ci         # the tier .ci/run calls (build/sanitize-ci): the three fuzz
#                                    # targets (2000 executions each) and a run-time-only program
#                                    # (a shipped body file loaded, the ten-link chain stepped)
#   FLEXCOND_FUZZ_RUNS=1000000 scripts/sanitize.sh -R fuzz_   # a long fuzz run
# Further arguments go to ctest.
source "$(dirname "$0")/common.sh"
flexcond_install_deps clang-14 libfuzzer-14-dev calculix-ccx python3-meshio
cd "$FLEXCOND_ROOT"
start=$(date +%s)
ci=0
if [ "${1:-}" = "--ci" ]; then
  ci=1
  shift
fi
build=build/sanitize
[ $ci = 1 ] && build=build/sanitize-ci
sanitizers="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g0" \
  -DCMAKE_CXX_FLAGS="$sanitizers" -DCMAKE_EXE_LINKER_FLAGS="$sanitizers" \
  -DFLEXCOND_BUILD_EXAMPLES=$([ $ci = 1 ] && echo OFF || echo ON) \
  -DFLEXCOND_PRECOMPILE_KERNELS=$([ $ci = 1 ] && echo OFF || echo ON) -DFLEXCOND_BUILD_BENCH=OFF -DFLEXCOND_SANITIZE=ON \
  -DFLEXCOND_FUZZ=ON -DFLEXCOND_FUZZ_RUNS="${FLEXCOND_FUZZ_RUNS:-$([ $ci = 1 ] && echo 2000 || echo 20000)}" $(flexcond_cmake_args "$build") >/dev/null
tier=(fuzz_calculix fuzz_matrix_market fuzz_body_file test_runtime_body)
if [ $ci = 1 ]; then
  cmake --build "$build" -j "$FLEXCOND_JOBS" --target "${tier[@]}"
  # The tier's tests: the fuzz runs and the shipped body's run-time program.
  set -- -R '^(fuzz_|test_runtime_body$)' "$@"
else
  cmake --build "$build" -j "$FLEXCOND_JOBS"
fi
built=$(date +%s)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build" --output-on-failure -j "$FLEXCOND_JOBS" "$@"
echo "flexcond sanitize: build $((built - start)) s, tests $(( $(date +%s) - built )) s"

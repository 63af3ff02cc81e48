#!/usr/bin/env bash
# The sanitizer tier (.ci/run calls it after scripts/test.sh): the suite built with clang-14 under
# AddressSanitizer and UndefinedBehaviorSanitizer, warnings as errors, and a bounded libFuzzer run
# of each reader's fuzz target (tests/fuzz). The allocation-count tests replace malloc and are left
# to scripts/test.sh; so is the install test, which builds a consumer with the system compiler.
#   scripts/sanitize.sh              # build and run
#   FLEXCOND_FUZZ_RUNS=1000000 scripts/sanitize.sh -R fuzz_   # a long fuzz run
# Further arguments go to ctest.
source "$(dirname "$0")/common.sh"
flexcond_install_deps clang-14 libfuzzer-14-dev calculix-ccx python3-meshio
cd "$FLEXCOND_ROOT"
start=$(date +%s)
# pointer-overflow is left out for now: Eigen offsets the null data pointer of a zero-size
# matrix in every coefficient of a product with a zero inner dimension (a rigid node's Psi a,
# 3 x 0 times 0 x 1), which the kernels form for rigid bodies in many places (docs/errors.md;
# the library's own blocks of zero-size matrices are skipped). ASan and every other UBSan check
# stay on.
sanitizers="-fsanitize=address,undefined -fno-sanitize=pointer-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B build/sanitize -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g0" \
  -DCMAKE_CXX_FLAGS="$sanitizers" -DCMAKE_EXE_LINKER_FLAGS="$sanitizers" \
  -DFLEXCOND_BUILD_EXAMPLES=ON -DFLEXCOND_BUILD_BENCH=OFF -DFLEXCOND_SANITIZE=ON \
  -DFLEXCOND_FUZZ=ON -DFLEXCOND_FUZZ_RUNS="${FLEXCOND_FUZZ_RUNS:-20000}" $(flexcond_cmake_args build/sanitize) >/dev/null
cmake --build build/sanitize -j "$FLEXCOND_JOBS"
built=$(date +%s)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build/sanitize --output-on-failure -j "$FLEXCOND_JOBS" "$@"
echo "flexcond sanitize: build $((built - start)) s, tests $(( $(date +%s) - built )) s"

#!/usr/bin/env bash
# Build the test configuration (optimised, assertions on) and run the whole suite, every label.
source "$(dirname "$0")/common.sh"
flexcond_install_deps
cd "$FLEXCOND_ROOT"
start=$(date +%s)
cmake -S . -B build/test -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g0" \
  -DFLEXCOND_BUILD_EXAMPLES=ON -DFLEXCOND_BUILD_BENCH=OFF $(flexcond_cmake_args build/test) >/dev/null
cmake --build build/test -j "$FLEXCOND_JOBS"
built=$(date +%s)
ctest --test-dir build/test --output-on-failure -j "$FLEXCOND_JOBS" "$@"
echo "flexcond: build $((built - start)) s, tests $(( $(date +%s) - built )) s"

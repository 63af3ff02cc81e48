#!/usr/bin/env bash
# Build the test configuration (optimised, assertions on) and run the whole suite, every label.
#   scripts/test.sh            # everything the suite builds and runs (CI: .ci/run)
#   scripts/test.sh --quick    # the tests labelled quick, built alone, for work between edits
# Further arguments go to ctest (e.g. -R test_reduction).
source "$(dirname "$0")/common.sh"
# The CalculiX round trip (tests/import) and the VTK read-back (meshio).
flexcond_install_deps calculix-ccx python3-meshio
cd "$FLEXCOND_ROOT"
quick=0
if [ "${1:-}" = "--quick" ]; then
  quick=1
  shift
fi
start=$(date +%s)
cmake -S . -B build/test -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g0" \
  -DFLEXCOND_BUILD_EXAMPLES=ON -DFLEXCOND_BUILD_BENCH=OFF $(flexcond_cmake_args build/test) >/dev/null
if [ $quick = 1 ]; then
  cmake --build build/test -j "$FLEXCOND_JOBS" --target flexcond_quick_tests
else
  cmake --build build/test -j "$FLEXCOND_JOBS"
fi
built=$(date +%s)
labels=()
[ $quick = 1 ] && labels=(-L quick)
ctest --test-dir build/test --output-on-failure -j "$FLEXCOND_JOBS" "${labels[@]}" "$@"
echo "flexcond: build $((built - start)) s, tests $(( $(date +%s) - built )) s"

#!/usr/bin/env bash
# Build the test configuration (optimised, assertions on, warnings as errors) and run the whole
# suite, every label.
#   scripts/test.sh            # everything the suite builds and runs (CI: .ci/run)
#   scripts/test.sh --quick    # the tests labelled quick, built alone, for work between edits
#   FLEXCOND_CXX=g++ scripts/test.sh   # the suite built with g++ 12 (build/test-g++)
# Further arguments go to ctest (e.g. -R test_reduction).
# The suite is compiled with Debian's clang-14 by default: on these template-heavy units it takes
# about 35 % less CPU than g++ 12, whose front end spends most of its time in overload resolution
# (docs/development.md). g++ still compiles the install test's consumer (tests/deploy) in every run.
source "$(dirname "$0")/common.sh"
cxx="${FLEXCOND_CXX:-clang++-14}"
build=build/test
compiler_packages=(clang-14)
if [ "$cxx" != clang++-14 ]; then
  build="build/test-$(basename "$cxx")"
  compiler_packages=()
fi
# The CalculiX round trip (tests/import) and the VTK read-back (meshio).
flexcond_install_deps "${compiler_packages[@]}" calculix-ccx python3-meshio
cd "$FLEXCOND_ROOT"
quick=0
if [ "${1:-}" = "--quick" ]; then
  quick=1
  shift
fi
start=$(date +%s)
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g0" \
  -DFLEXCOND_BUILD_EXAMPLES=ON -DFLEXCOND_BUILD_BENCH=OFF $(flexcond_cmake_args "$build") >/dev/null
if [ $quick = 1 ]; then
  cmake --build "$build" -j "$FLEXCOND_JOBS" --target flexcond_quick_tests
else
  cmake --build "$build" -j "$FLEXCOND_JOBS"
fi
built=$(date +%s)
labels=()
[ $quick = 1 ] && labels=(-L quick)
ctest --test-dir "$build" --output-on-failure -j "$FLEXCOND_JOBS" "${labels[@]}" "$@"
echo "flexcond: build $((built - start)) s, tests $(( $(date +%s) - built )) s"

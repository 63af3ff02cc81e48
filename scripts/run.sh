#!/usr/bin/env bash
# Build in Release and run the main job. Extra arguments go to the example.
source "$(dirname "$0")/common.sh"
flexcond_install_deps
cd "$FLEXCOND_ROOT"
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DFLEXCOND_BUILD_TESTS=OFF $(flexcond_cmake_args) >/dev/null
cmake --build build/release -j "$FLEXCOND_JOBS" --target reduction_accuracy
mkdir -p results
./build/release/examples/reduction_accuracy "$@"

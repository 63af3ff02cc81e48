#!/usr/bin/env bash
# Build in Release and run the main job: the ten-body flexible pendulum (2 s, 8 modes per link
# by default), conventional and condensed solves side by side, then plot the tip path.
# Extra arguments go to the example, e.g. scripts/run.sh --modes 16 --integrator genalpha --step 1e-3
source "$(dirname "$0")/common.sh"
flexcond_install_deps
cd "$FLEXCOND_ROOT"
# -march=native: the program runs on the machine that builds it (FLEXCOND_NATIVE, CMakeLists.txt).
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DFLEXCOND_BUILD_TESTS=OFF -DFLEXCOND_BUILD_BENCH=OFF -DFLEXCOND_NATIVE=ON \
  $(flexcond_cmake_args build/release) >/dev/null
cmake --build build/release -j "$FLEXCOND_JOBS" --target ten_body_pendulum
mkdir -p results
./build/release/examples/ten_body_pendulum "$@"
if command -v gnuplot >/dev/null 2>&1; then
  gnuplot scripts/plot_pendulum.gp && echo "  wrote results/ten_body_pendulum.png"
fi

#!/usr/bin/env bash
# Cold build times (no ccache) of the two quick-start builds, as docs/performance.md reports them:
#   1. run.sh's build: Release, -march=native, target ten_body_pendulum;
#   2. test.sh's build: the whole suite and the examples.
# Each in a fresh build directory under build/timing-*, with every translation unit timed (wall
# seconds and peak compiler memory) into results/build_times_*.txt, slowest first.
#   scripts/build_times.sh            # both
#   scripts/build_times.sh run|test   # one
source "$(dirname "$0")/common.sh"
flexcond_install_deps
cd "$FLEXCOND_ROOT"
mkdir -p results
launcher="$FLEXCOND_ROOT/scripts/tu_time.sh"
gen=()
command -v ninja >/dev/null 2>&1 && gen=(-G Ninja)
measure() {  # name, build dir, target, cmake args...
  local name=$1 dir=$2 target=$3
  shift 3
  rm -rf "$dir"
  export FLEXCOND_TU_LOG="$FLEXCOND_ROOT/results/build_times_$name.raw"
  rm -f "$FLEXCOND_TU_LOG"
  cmake -S . -B "$dir" "${gen[@]}" -DCMAKE_CXX_COMPILER_LAUNCHER="$launcher" "$@" >/dev/null
  local start=$(date +%s)
  if ! cmake --build "$dir" -j "$FLEXCOND_JOBS" ${target:+--target "$target"} > "results/build_times_$name.log" 2>&1; then
    echo "flexcond: $name build failed (results/build_times_$name.log)" >&2
    exit 1
  fi
  local wall=$(( $(date +%s) - start ))
  {
    echo "# $name build: $wall s wall on $FLEXCOND_JOBS jobs, $(nproc) cores; per translation unit: wall s, peak KiB, object"
    sort -rn "$FLEXCOND_TU_LOG"
  } > "results/build_times_$name.txt"
  rm -f "$FLEXCOND_TU_LOG"
  echo "flexcond: $name build $wall s (slowest units in results/build_times_$name.txt)"
  head -6 "results/build_times_$name.txt" | tail -5
}
what=${1:-both}
if [ "$what" = run ] || [ "$what" = both ]; then
  measure run build/timing-run ten_body_pendulum -DCMAKE_BUILD_TYPE=Release -DFLEXCOND_BUILD_TESTS=OFF \
    -DFLEXCOND_BUILD_BENCH=OFF -DFLEXCOND_NATIVE=ON
fi
if [ "$what" = test ] || [ "$what" = both ]; then
  measure test build/timing-test "" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g0" \
    -DFLEXCOND_BUILD_EXAMPLES=ON -DFLEXCOND_BUILD_BENCH=OFF
fi

#!/usr/bin/env bash
# Compile time and peak compiler memory of a user's translation unit, with the flags of the
# Release benchmark build (-O3 -march=native, no ccache), compiled alone (-c):
#   - the pendulum unit (bench/compile/pendulum_tu.cpp) for 1, 10 and 50 bodies, one mode count for
#     all (equal) or up to ten (distinct);
#   - the three-body consumer file (bench/compile/consumer_tu.cpp: links from the set-up wing, a
#     spatial arm, a generalized-alpha loop);
# each header-only and with the precompiled kernels (flexcond::kernels: -DFLEXCOND_PRECOMPILED_KERNELS).
# Writes results/compile_times.csv (wall and CPU seconds; the CPU seconds do not depend on what else
# the machine runs).
#   scripts/compile_bench.sh            # every configuration
#   scripts/compile_bench.sh quick      # without the 50-body units
source "$(dirname "$0")/common.sh"
cd "$FLEXCOND_ROOT"
mkdir -p results
out=results/compile_times.csv
echo "bodies,mode_counts,wall_s,peak_mib,kernels,cpu_s" > "$out"
flags=(-std=c++20 -O3 -DNDEBUG -march=native -Iinclude -isystem /usr/include/eigen3 -c -o /dev/null)
measure() {  # label bodies kinds kernels file defines...
  local bodies=$1 kinds=$2 kernels=$3 file=$4
  shift 4
  local kdef=()
  [ "$kernels" = precompiled ] && kdef=(-DFLEXCOND_PRECOMPILED_KERNELS)
  local tmp
  tmp=$(mktemp)
  /usr/bin/time -f "%e %M %U %S" -o "$tmp" g++ "${flags[@]}" "${kdef[@]}" "$@" "$file"
  read -r wall kib user sys < "$tmp"
  rm -f "$tmp"
  local cpu
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
  echo "$bodies,$kinds,$wall,$(( kib / 1024 )),$kernels,$cpu" >> "$out"
  echo "flexcond: $file, $bodies bodies, $kinds, $kernels kernels: ${cpu} s CPU (${wall} s wall), $(( kib / 1024 )) MiB"
}
configs=("1 0" "10 0" "10 1" "50 0" "50 1")
[ "${1:-}" = quick ] && configs=("1 0" "10 0" "10 1")
for kernels in header precompiled; do
  for cfg in "${configs[@]}"; do
    set -- $cfg
    measure "$1" "$([ "$2" = 1 ] && echo distinct || echo equal)" $kernels bench/compile/pendulum_tu.cpp \
      -DFC_BODIES="$1" -DFC_DISTINCT="$2"
  done
  measure 3 consumer $kernels bench/compile/consumer_tu.cpp
done

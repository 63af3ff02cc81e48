#!/usr/bin/env bash
# Compile time and peak compiler memory of the pendulum translation unit (bench/compile/pendulum_tu.cpp)
# for 1, 10 and 50 bodies, one mode count for all (equal) or up to ten (distinct), with the flags of the
# Release benchmark build (-O3 -march=native, no ccache). Writes results/compile_times.csv.
#   scripts/compile_bench.sh
source "$(dirname "$0")/common.sh"
cd "$FLEXCOND_ROOT"
mkdir -p results
out=results/compile_times.csv
echo "bodies,mode_counts,wall_s,peak_mib" > "$out"
flags=(-std=c++20 -O3 -DNDEBUG -march=native -Iinclude -isystem /usr/include/eigen3 -c -o /dev/null)
for cfg in "1 0" "10 0" "10 1" "50 0" "50 1"; do
  set -- $cfg
  tmp=$(mktemp)
  /usr/bin/time -f "%e %M" -o "$tmp" g++ "${flags[@]}" -DFC_BODIES="$1" -DFC_DISTINCT="$2" bench/compile/pendulum_tu.cpp
  read -r wall kib < "$tmp"
  rm -f "$tmp"
  kinds=$([ "$2" = 1 ] && echo distinct || echo equal)
  echo "$1,$kinds,$wall,$(( kib / 1024 ))" >> "$out"
  echo "flexcond: pendulum TU, $1 bodies, $kinds mode counts: ${wall} s, $(( kib / 1024 )) MiB"
done

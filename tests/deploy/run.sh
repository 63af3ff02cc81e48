#!/usr/bin/env bash
# Installs the build tree <build> into <work>/prefix, builds tests/deploy against that install and
# runs the programs: the run-time-only ones must print the tips of the set-up one, bit for bit.
set -euo pipefail
build=$1
work=$2
src="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# Nothing of the study tools is installed.
if [ -d "$work/prefix/include/flexcond/study" ]; then echo "study headers installed" >&2; exit 1; fi
test -f "$work/prefix/share/doc/flexcond/LICENSE"
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" -j 2 >/dev/null
a=$("$work/build/deploy_runtime")
b=$("$work/build/deploy_setup")
echo "$a"
echo "$b"
[ "${a#runtime }" = "${b#setup }" ] || { echo "the two programs differ" >&2; exit 1; }
c=$("$work/build/deploy_default")
d=$("$work/build/deploy_setup" default)
echo "$c"
echo "$d"
[ "${c#default }" = "${d#setup }" ] || { echo "the default link differs from its in-process reduction" >&2; exit 1; }
echo "deploy: ok"

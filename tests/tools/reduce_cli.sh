#!/usr/bin/env bash
# The command lines docs/guide.md shows for flexcond-reduce, run as written (in a scratch
# directory): each must write what it names. Usage: reduce_cli.sh <flexcond-reduce> <dir>
set -euo pipefail
reduce=$1
mkdir -p "$2" && cd "$2"
flexcond-reduce() { "$reduce" "$@"; }
flexcond-reduce --modes 8 --name arm_link --header arm_link.hpp --file arm_link.fcbody \
                --length 0.8 --elements 10 --section 0.03x0.02 --E 7e10 --nu 0.33 --rho 2700 --damping 0.01
test -s arm_link.hpp && test -s arm_link.fcbody
# A bad option is refused with status 2 and a message.
if flexcond-reduce --modes 8 --file x.fcbody --point ROOT 2> err.txt; then exit 1; fi
grep -q "need an FE body" err.txt
if flexcond-reduce --modes 8 --file x.fcbody --calculix none --point ROOT --length 2 2> err.txt; then exit 1; fi
grep -q "describes a beam link" err.txt
echo "reduce_cli: ok"

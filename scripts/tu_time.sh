#!/usr/bin/env bash
# Compiler launcher for scripts/build_times.sh: runs one compile under /usr/bin/time and appends
# "<wall s> <peak KiB> <object>" to $FLEXCOND_TU_LOG.
out=unknown
prev=
for a in "$@"; do
  [ "$prev" = "-o" ] && out=$a
  prev=$a
done
tmp=$(mktemp)
/usr/bin/time -f "%e %M" -o "$tmp" "$@"
rc=$?
echo "$(cat "$tmp") $out" >> "${FLEXCOND_TU_LOG:-/dev/null}"
rm -f "$tmp"
exit $rc

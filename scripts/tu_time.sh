#!/usr/bin/env bash
# Compiler launcher for scripts/build_times.sh: runs one compile under /usr/bin/time and appends
# "<wall s> <peak KiB> <object> <CPU s>" to $FLEXCOND_TU_LOG. CPU seconds (user + system) hardly
# depend on what else the machine runs; wall seconds do.
out=unknown
prev=
for a in "$@"; do
  [ "$prev" = "-o" ] && out=$a
  prev=$a
done
tmp=$(mktemp)
/usr/bin/time -f "%e %M %U %S" -o "$tmp" "$@"
rc=$?
read -r wall peak user sys < "$tmp"
echo "$wall $peak $out $(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')" >> "${FLEXCOND_TU_LOG:-/dev/null}"
rm -f "$tmp"
exit $rc

#!/bin/sh
# loader_bench.sh HUGBENCH [WORK_DIR]
#
# How long the file loaders take to refuse (or read) large hostile files, and
# how much memory they use (issue 15, item 5).  Each file is about 1 MiB (the
# loaders' size cap); each line printed: the file, the command's exit status,
# CPU seconds (user + system), the largest resident set, and the first line
# of what it said.  No test depends on these figures: they are for reading.
#
#   keys       145,000 distinct top-level keys in a scenario
#   keys19999  19,999 of them: just under the cap on keys, so that the whole
#              of pass 1 runs before the first unknown key is refused
#   dupkeys    the same, the last one given twice
#   params     one timeline event whose params mapping has 80,000 keys
#   list       a flow list of 500,000 entries (requirements: [a, a, ...])
#   vkeys      145,000 distinct keys in a vehicle file (glide --vehicle)
set -u
hb=$1 work=${2:-$(mktemp -d)}
mkdir -p "$work" || exit 1
ex=$(cd "$(dirname "$0")/../.." && pwd)/tests/scenario/data/example.yaml
awk 'BEGIN { for (i = 0; i < 145000; i++) printf "%x:\n", i }' >"$work/keys.yaml"
{ cat "$work/keys.yaml"; echo "0:"; } >"$work/dupkeys.yaml"
head -n 19999 "$work/keys.yaml" >"$work/keys19999.yaml"
{
  grep -v '^timeline:\|^  - {when\|^  - {at' "$ex"
  printf 'timeline:\n  - {at: {value: 1, unit: s}, action: set, params: {'
  awk 'BEGIN { for (i = 0; i < 80000; i++) printf "%sp%x: 1", i ? ", " : "", i }'
  printf '}}\n'
} | sed "s|^vehicle:.*|vehicle: $(dirname "$ex")/../../../fixtures/vehicles/hug200.yaml|" >"$work/params.yaml"
{
  printf 'format: 1\nrequirements: ['
  awk 'BEGIN { for (i = 0; i < 500000; i++) printf "%sa", i ? "," : "" }'
  printf ']\n'
} >"$work/list.yaml"
cp "$work/keys.yaml" "$work/vkeys.yaml"
printf '%-12s %8s %5s %9s %10s  %s\n' file bytes exit cpu_s max_rss_kb said
for f in keys keys19999 dupkeys params list vkeys; do
  if [ "$f" = vkeys ]; then set -- "$hb" glide --vehicle "$work/$f.yaml"; else
    set -- "$hb" test --out "$work/out-$f" "$work/$f.yaml"; fi
  /usr/bin/time -f '%U %S %M' -o "$work/time" timeout -k 5 300 "$@" >"$work/said" 2>&1
  rc=$?
  cpu=$(tail -n 1 "$work/time" | awk '{ printf "%.2f", $1 + $2 }')
  rss=$(tail -n 1 "$work/time" | awk '{ print $3 }')
  printf '%-12s %8s %5s %9s %10s  %.100s\n' "$f" "$(wc -c <"$work/$f.yaml")" "$rc" "$cpu" "$rss" \
    "$(grep -v 'nothing was started' "$work/said" | head -n 1)"
done

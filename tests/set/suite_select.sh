#!/bin/sh
# hugbench suite --list / --filter / --shard: the shards 1/3, 2/3, 3/3 are
# the sorted list cut in three, every scenario in exactly one; bad shard
# forms are refused with exit 2; --set of a key a scenario lacks names it.
set -eu
HB=$1 SRC=$2 W=$3
rm -rf "$W" && mkdir -p "$W"
D=$SRC/fixtures/scenarios
"$HB" suite --list "$D" > "$W/all"
n=$(wc -l < "$W/all")
test "$n" -ge 10
cut -f1 "$W/all" | LC_ALL=C sort -c
for k in 1 2 3; do "$HB" suite --list --shard $k/3 "$D" > "$W/s$k"; done
cat "$W/s1" "$W/s2" "$W/s3" | cmp - "$W/all"
test -s "$W/s1" && test -s "$W/s2" && test -s "$W/s3"
# filters: a glob on the id, a tag, a requirement, an exclusion
"$HB" suite --list --filter 'nominal-*' "$D" | cut -f1 > "$W/f1"
printf 'nominal-glide-30\nnominal-glide-35\n' | cmp - "$W/f1"
"$HB" suite --list --filter 'req:HUG-REQ-060' "$D" | grep -q '^leak	'
"$HB" suite --list --filter 'tag:short' "$SRC/tests/set" | grep -q '^set-short	short,set	'
test -z "$("$HB" suite --list --filter 'tag:short,!set-*' "$SRC/tests/set")"
for bad in 3/2 0/2 1/0 1/ /3 a/b 1/3x -1/3; do
  rc=0; "$HB" suite --list --shard "$bad" "$D" > /dev/null 2> "$W/err" || rc=$?
  test "$rc" = 2 || { echo "--shard $bad: exit $rc"; exit 1; }
  grep -q -- "--shard '$bad'" "$W/err"
done
# a --set key that one scenario lacks: named, exit 3, nothing run
rc=0; "$HB" suite --out "$W/out" --set 'checks[max-depth].band[1]=210' "$D" > /dev/null 2> "$W/err" || rc=$?
test "$rc" = 3
grep -q "has no entry 'max-depth'" "$W/err"
test ! -e "$W/out/junit.xml"
echo "suite_select: ok"

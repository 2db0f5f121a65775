#!/bin/sh
# Limits that must be refused, never met silently: more scenario files than
# a suite or a test takes (260 in a folder: 256 were run, which 256 by the
# directory's order), and paths too long for a run directory (every composed
# path is checked: a cut path is an error, and nothing is written).
# usage: limits.sh HUGBENCH SOURCE_DIR WORK_DIR
set -eu
HB=$1 SRC=$2 W=$3
rm -rf "$W" && mkdir -p "$W/many"
S=$SRC/tests/set/short.yaml
fail() { echo "FAIL: $*"; exit 1; }
i=0
while [ $i -lt 260 ]; do
  sed -e "s|^id: .*|id: s$i|" -e "s|^vehicle: \(.*\)|vehicle: $SRC/fixtures/vehicles/hug200.yaml|" "$S" > "$W/many/s$i.yaml"
  i=$((i + 1))
done
set +e
"$HB" suite --no-dds --quiet --list "$W/many" > "$W/suite.log" 2>&1; rc=$?
set -e
cat "$W/suite.log" | tail -3
[ "$rc" = 3 ] || fail "suite of 260 files: exit $rc, expected 3"
grep -q "more than 256 scenarios" "$W/suite.log" || fail "suite: the limit not named"
set +e
"$HB" test --no-dds --quiet --out "$W/o" "$W"/many/*.yaml > "$W/test.log" 2>&1; rc=$?
set -e
[ "$rc" = 3 ] || fail "test of 260 files: exit $rc, expected 3"
grep -q "more than 256 scenarios" "$W/test.log" || fail "test: the limit not named"
[ ! -e "$W/o" ] || fail "test of 260 files wrote $W/o"
# an --out whose run directory does not fit in a path
deep=$W/d
k=0
while [ $k -lt 16 ]; do deep=$deep/$(printf '%0250d' 0); k=$((k + 1)); done
set +e
"$HB" test --no-dds --quiet --out "$deep" "$S" > "$W/deep.log" 2>&1; rc=$?
set -e
tail -2 "$W/deep.log"
[ "$rc" = 3 ] || fail "a run directory too long: exit $rc, expected 3"
grep -q "the run directory's path.* is too long" "$W/deep.log" || fail "too long not named"
[ ! -e "$W/d" ] || fail "a run directory too long: something was created"
# the same through run --out, one under the limit of a path but over the run's
deep=$W/r
k=0
while [ $k -lt 4 ]; do deep=$deep/$(printf '%0250d' 0); k=$((k + 1)); done
set +e
"$HB" run --no-dds --reference "--mission glide" --clock lockstep --duration 2 --out "$deep" > "$W/run.log" 2>&1; rc=$?
set -e
tail -2 "$W/run.log"
[ "$rc" = 2 ] || fail "run --out too long: exit $rc, expected 2"
grep -q "the run directory's path is too long" "$W/run.log" || fail "run: too long not named"
[ ! -e "$W/r" ] || fail "run --out too long: something was created"
echo "PASS limits"

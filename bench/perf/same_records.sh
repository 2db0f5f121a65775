#!/usr/bin/env bash
# same_records.sh REV_A REV_B [OUT]
#
# A refactoring's proof: builds the two revisions of this repository (each in
# a git worktree of its own under OUT, default /tmp/hug-same-records), runs
# every shipped scenario (fixtures/scenarios/*.yaml) with each, in lockstep on
# the in-process bus, and compares the records byte for byte: telemetry.csv,
# events.csv, trace.log and verdicts.json of every scenario.  run.json and
# summary.txt are left out (they carry the wall clock, the revision and the
# paths).  Prints one line per scenario and a total; exit 0 when every record
# is the same, 1 when one differs, 2 when a revision does not build or run.
#
#   bench/perf/same_records.sh HEAD~1 HEAD
set -uo pipefail
[ $# -ge 2 ] || { sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "$0"; exit 2; }
a=$1 b=$2 out=${3:-/tmp/hug-same-records}
src=$(git -C "$(dirname "$0")" rev-parse --show-toplevel) || exit 2
ra=$(git -C "$src" rev-parse --verify -q "$a^{commit}") || { echo "same_records: $a is not a revision" >&2; exit 2; }
rb=$(git -C "$src" rev-parse --verify -q "$b^{commit}") || { echo "same_records: $b is not a revision" >&2; exit 2; }
# OUT is this script's own: an existing OUT is emptied only when it made it
if [ -e "$out" ] && [ ! -f "$out/.hugbench-same-records" ]; then
  echo "same_records: $out exists and is not this script's (no .hugbench-same-records): give a new OUT" >&2
  exit 2
fi
for w in "$out"/tree-*; do [ -d "$w" ] && git -C "$src" worktree remove --force "$w" 2>/dev/null; done
rm -rf "$out" && mkdir -p "$out" && : >"$out/.hugbench-same-records" || exit 2
build() { # REV NAME: a worktree and a build of it; prints the hugbench path
  local w=$out/tree-$2
  git -C "$src" worktree add -q --detach "$w" "$1" >&2 || return 1
  cmake -S "$w" -B "$w/build" >"$out/$2-cmake.log" 2>&1 &&
    cmake --build "$w/build" -j2 --target hugbench >"$out/$2-build.log" 2>&1 || {
      echo "same_records: $1 does not build (see $out/$2-build.log)" >&2; return 1; }
  echo "$w/build/bench/hugbench"
}
ha=$(build "$ra" a) || exit 2
hb=$(build "$rb" b) || exit 2
scn=$src/fixtures/scenarios
for h in a b; do
  bin=ha; [ $h = b ] && bin=hb
  # each revision flies its own tree's scenarios: the fixtures are part of it
  "${!bin}" suite -j 2 --no-dds --out "$out/runs-$h" "$out/tree-$h/fixtures/scenarios" >"$out/runs-$h.log" 2>&1
  rc=$?
  [ $rc -le 1 ] || { echo "same_records: the suite of $h exits $rc (see $out/runs-$h.log)" >&2; exit 2; }
done
n=0 bad=0
for d in "$out"/runs-a/*/; do
  id=$(basename "$d")
  [ -f "$d/telemetry.csv" ] || continue
  n=$((n + 1))
  diff=""
  for f in telemetry.csv events.csv trace.log verdicts.json; do
    cmp -s "$d/$f" "$out/runs-b/$id/$f" || diff="$diff $f"
  done
  if [ -n "$diff" ]; then echo "DIFF  $id:$diff"; bad=$((bad + 1)); else echo "same  $id"; fi
done
nb=$(find "$out/runs-b" -mindepth 2 -maxdepth 2 -name telemetry.csv | wc -l)
[ "$nb" -eq "$n" ] || { echo "DIFF  $n scenarios at $a, $nb at $b"; bad=$((bad + 1)); }
for w in "$out"/tree-*; do git -C "$src" worktree remove --force "$w" 2>/dev/null; done
echo "same_records: $((n - bad)) of $n scenarios with the same telemetry, events, trace and verdicts ($a = ${ra:0:12}, $b = ${rb:0:12})"
[ "$bad" -eq 0 ]

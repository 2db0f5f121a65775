#!/usr/bin/env bash
# campaign_bench.sh HUGBENCH [RUNS]
#
# What the campaign machinery costs, measured against the same work without
# it, back to back on this machine:
#   1. runs per minute of a campaign of RUNS (default 100) runs of a 300 s
#      scenario (the nominal 35 deg glide cut to 300 s, its starting depth
#      dispersed), `campaign run -j 2`, against `test --repeat RUNS -j 2` of
#      the same scenario (the same runs less the campaign: no plan, no
#      children exec'd, no merge), three rounds alternating, medians; the
#      ratio campaign / plain is the machinery's cost (target: at most 1.05);
#   2. the resident memory of the campaign process over a campaign of 1000
#      short runs (20 s each), sampled every 0.2 s with the count of runs
#      ended: while the runs run, after the first tenth and at the last
#      (flat: within 1 MiB), and the peak of the merge at the end (which
#      holds the 1000 records' results once, as campaign.json does).
# Not a test: it prints figures (bench/perf/benchmarks.sh collects them).
set -uo pipefail
hb=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
runs=${2:-100}
src=$(cd "$(dirname "$0")/../.." && pwd)
w=$(mktemp -d)
trap 'rm -rf "$w"' EXIT
# the scenario: a lockstep glide of 300 s (20 s for the memory part), one check
scn=$w/glide.yaml
cat >"$scn" <<EOF
format: 1
id: bench-glide
title: "A 300 s lockstep glide for the campaign benchmark"
expect: pass
requirements: [BENCH]
vehicle: $src/fixtures/vehicles/hug200.yaml
environment: {density: {value: 998, unit: kg/m^3}, seabed: {value: 1, unit: km}}
initial: {depth: {value: 0.5, unit: m}, ballast: {value: 0, unit: cc}}
clock: lockstep
duration: {value: 300, unit: s}
seed: 7
controller: {kind: reference, mission: glide, args: "--depth 200 --angle 35"}
checks:
  - {id: max-depth, kind: max, signal: depth_m, band: [0, 205]}
EOF

cat >"$w/speed.yaml" <<EOF
format: 1
id: bench-speed
seed: 7
samples: $runs
scenarios: [$scn]
parameters:
  - {key: initial.depth, dist: uniform, lo: 0.45 m, hi: 0.55 m}
EOF
now() { date +%s.%N; }
el() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }
bench_campaign_t=() plain_t=()
for round in 1 2 3; do
  t0=$(now)
  "$hb" campaign run "$w/speed.yaml" --out "$w/c$round" -j 2 --quiet >/dev/null 2>"$w/c$round.err" ||
    { echo "campaign_bench: campaign run: exit $? ($(tail -2 "$w/c$round.err"))"; exit 1; }
  t1=$(now)
  "$hb" test --repeat "$runs" -j 2 --quiet --no-dds --out "$w/p$round" "$scn" \
    >/dev/null 2>"$w/p$round.err" || { echo "campaign_bench: test --repeat: exit $?"; exit 1; }
  t2=$(now)
  bench_campaign_t+=("$(el "$t0" "$t1")")
  plain_t+=("$(el "$t1" "$t2")")
  rm -rf "$w/c$round" "$w/p$round"
done
med() { printf '%s\n' "$@" | sort -g | sed -n "$(( ($# + 1) / 2 ))p"; }
mc=$(med "${bench_campaign_t[@]}") mp=$(med "${plain_t[@]}")
echo "campaign_bench: $runs runs of a 300 s scenario, -j 2, three rounds alternating (medians):"
awk -v c="$mc" -v p="$mp" -v n="$runs" 'BEGIN {
  printf "  campaign run         %7.2f s  %6.1f runs per minute\n", c, 60 * n / c
  printf "  test --repeat        %7.2f s  %6.1f runs per minute\n", p, 60 * n / p
  printf "  ratio campaign / plain %.3f (target <= 1.05)\n", c / p }'
echo "  rounds: campaign ${bench_campaign_t[*]} s; plain ${plain_t[*]} s"

cat >"$w/mem.yaml" <<EOF
format: 1
id: bench-memory
seed: 11
samples: 1000
scenarios: [$scn]
parameters:
  - {key: duration, values: ["20 s"]}
  - {key: initial.depth, dist: uniform, lo: 0.45 m, hi: 0.55 m}
EOF
"$hb" campaign run "$w/mem.yaml" --out "$w/m" -j 2 --quiet >/dev/null 2>"$w/m.err" &
pid=$!
: >"$w/rss"
while kill -0 $pid 2>/dev/null; do # resident KiB, and how many runs have ended
  r=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null)
  d=$(find "$w/m/runs" -maxdepth 2 -name status 2>/dev/null | wc -l)
  [ -n "$r" ] && echo "$r $d" >>"$w/rss"
  sleep 0.2
done
wait $pid || { echo "campaign_bench: the 1000-run campaign: exit $? ($(tail -2 "$w/m.err"))"; exit 1; }
n=$(grep -c . "$w/rss")
[ "$n" -ge 10 ] || { echo "campaign_bench: only $n memory samples"; exit 1; }
# while the runs run (the pool), then while they are merged (campaign.json,
# junit.xml and the report of 1000 runs: memory that grows with the runs, once)
awk '{ if ($2 < 1000) { run[++nr] = $1; at[nr] = $2; if ($1 > mr) mr = $1 } else { if ($1 > mm) mm = $1; nm++ } }
  END {
    w = int(nr / 10) + 1
    d = run[nr] - run[w]
    printf "  campaign process over 1000 runs of 20 s: while they run, resident %d KiB after %d runs, %d KiB after %d, at most %d KiB (%d samples); change %+d KiB: %s\n",
      run[w], at[w], run[nr], at[nr], mr, nr, d, (d <= 1024 ? "flat" : "GROWS")
    printf "  while merging the 1000 records (campaign.json, junit.xml, report.html): at most %d KiB (%d samples)\n", mm, nm }' "$w/rss"

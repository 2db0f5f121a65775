#!/bin/sh
# campaign_load_bench.sh HUGBENCH [BASELINE_HUGBENCH] [WORK_DIR]
#
# How long `hugbench campaign list` takes to load, check and expand a
# campaign of 16 parameters (tests/campaign/many_runs.sh: two grids of 10
# values and 14 dispersions over tests/set/short.yaml) of 1,000, 10,000 and
# 100,000 runs (the documented maximum): CPU seconds (user + system), peak
# resident memory, and the CPU time per run, whose ratio between the sizes
# shows whether loading is linear in the runs.  With BASELINE_HUGBENCH
# (another build, e.g. of the revision before), the same for it, measured
# in the same run, at 1,000 runs (and at 100,000 with
# HUG_LOADER_BENCH_FULL=1: the loader that loaded every run once per
# parameter needs about 40 minutes there), and the ratio of the two.
#
# Measured back to back on 2 shared cores (issue 23, item 18), `campaign
# list` of 100,000 runs x 16 parameters (many_runs.sh ... 1000): the loader
# of b492524 (every run loaded once per parameter, 8 KiB of command per
# run) 2657 s of CPU (2057 user + 600 system; 3850 s wall), 755 MiB peak
# resident; this one 2.27 s of CPU (2.94 s wall), 72 MiB: 1170x less CPU,
# 10x less memory.  The same 100,000 ids, seeds and commands but for the
# truncnormal parameter's draws (now by the inverse CDF).
set -u
hb=$1 base=${2:-} work=${3:-$(mktemp -d)}
src=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$work" || exit 1
# measure NAME BINARY SAMPLES: prints a line; sets cpu
measure() {
  sh "$src/tests/campaign/many_runs.sh" "$src/tests/set/short.yaml" "$3" >"$work/c$3.yaml"
  /usr/bin/time -f '%U %S %M' -o "$work/time" "$2" campaign list "$work/c$3.yaml" >"$work/list" 2>"$work/err"
  rc=$?
  cpu=$(awk '{ printf "%.2f", $1 + $2 }' "$work/time")
  awk -v n="$1" -v r="$((100 * $3))" -v rc="$rc" -v l="$(wc -l <"$work/list")" '{ c = $1 + $2;
    printf "%-9s %7d runs x 16 parameters: exit %d, %6d listed, %8.2f s CPU, %7.1f us per run, peak RSS %7.1f MB\n",
      n, r, rc, l, c, 1e6 * c / r, $3 / 1024 }' "$work/time"
}
for s in 10 100 1000; do
  measure this "$hb" $s
  eval "cpu_$s=$cpu"
done
awk -v a="$cpu_10" -v b="$cpu_1000" 'BEGIN { if (a > 0) printf "this: 100x the runs (1,000 -> 100,000) takes %.1fx the CPU time (linear: at most 100x)\n", b / a }'
if [ -n "$base" ]; then
  measure baseline "$base" 10
  awk -v a="$cpu_10" -v b="$cpu" 'BEGIN { if (a > 0) printf "baseline / this at 1,000 runs: %.1fx the CPU time\n", b / a }'
  if [ "${HUG_LOADER_BENCH_FULL:-0}" = 1 ]; then
    measure baseline "$base" 1000
    awk -v a="$cpu_1000" -v b="$cpu" 'BEGIN { if (a > 0) printf "baseline / this at 100,000 runs: %.0fx the CPU time\n", b / a }'
  fi
fi

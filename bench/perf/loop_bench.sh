#!/usr/bin/env bash
# loop_bench.sh HUGBENCH HUGCTL IFNAME [SECONDS]
#
# Benchmarks of the closed loop on a CAN interface (run it on vcan with
# HUG_VCAN_LABEL='^vcan-bench$' tests/vcan/run-vcan.sh build -V):
#   1. lockstep speed: a full 35 deg dive-and-climb cycle of the reference
#      controller, simulated seconds per wall second;
#   2. real-time wake latency of the bench loop at a 1 ms period, with the
#      controller on the bus, next to cyclictest (rt-tests) at the same period
#      measured in the same run, as ratios (p50, p99, max).
set -euo pipefail
hb=$1 ctl=$2 ifname=$3 secs=${4:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

t0=$(date +%s.%N)
"$hb" run --if "$ifname" --clock lockstep --duration 2500 --until-done --quiet \
  --out "$work/lockstep" --controller "$ctl --mission glide --depth 200 --angle 35" --controller-ready
t1=$(date +%s.%N)
sim=$(tail -n 1 "$work/lockstep/telemetry.csv" | cut -d, -f1)
awk -v s="$sim" -v a="$t0" -v b="$t1" 'BEGIN {
  printf "lockstep: full 35 deg cycle, %.1f s simulated in %.1f s wall: %.1f simulated s per wall s\n", s, b - a, s / (b - a) }'

if ! command -v cyclictest >/dev/null 2>&1; then
  echo "cyclictest (rt-tests) is not installed: no latency baseline" >&2
  exit 1
fi
# cyclictest: one thread, SCHED_FIFO 80, 1000 us period, absolute timers,
# a histogram to 10 ms; its summary gives min/avg/max, the histogram p50/p99.
loops=$((secs * 1000))
cyclictest -q -m -p 80 -i 1000 -l "$loops" -h 10000 > "$work/cyclic.txt" 2>&1 || true
"$hb" run --if "$ifname" --clock realtime --duration "$secs" --priority 80 --max-overruns 100% --max-latency 3600 --quiet \
  --out "$work/rt" --controller "$ctl --mission glide --depth 30"
line=$(grep "wake latency" "$work/rt/summary.txt")
echo "bench loop: $line"
awk -v line="$line" '
  /^[0-9]+/ { n[$1 + 0] = $2; total += $2 }
  /# Max Latencies:/ { max = $4 }
  END {
    c = 0; p50 = -1; p99 = -1
    for (i = 0; i < 10000; i++) { c += n[i]; if (p50 < 0 && c >= 0.5 * total) p50 = i; if (p99 < 0 && c >= 0.99 * total) p99 = i }
    match(line, /p50 [0-9.]+/); b50 = substr(line, RSTART + 4, RLENGTH - 4)
    match(line, /p99 [0-9.]+/); b99 = substr(line, RSTART + 4, RLENGTH - 4)
    match(line, /max [0-9.]+/); bmax = substr(line, RSTART + 4, RLENGTH - 4)
    printf "cyclictest: p50 %d us, p99 %d us, max %d us over %d wake-ups\n", p50, p99, max, total
    printf "ratios bench / cyclictest: p50 %.2f, p99 %.2f, max %.2f\n", \
      (p50 > 0 ? b50 / p50 : 0), (p99 > 0 ? b99 / p99 : 0), (max > 0 ? bmax / max : 0)
  }' "$work/cyclic.txt"

# 3. the loop's wake latency with DDS publishing off, on with nobody
#    listening, and on with a monitor subscribed (the same run, one after
#    the other): publishing happens in a non-real-time thread fed by a ring,
#    so the loop should not see it.
lat_of() { grep "wake latency" "$1/summary.txt" | sed -E 's/.*p50 ([0-9.]+) us, p99 ([0-9.]+) us, max ([0-9.]+) us.*/\1 \2 \3/'; }
for mode in off on watched; do
  args=()
  mon=
  case $mode in
  off) args=(--no-dds) ;;
  watched)
    "$hb" monitor --csv --timeout 120 > "$work/monitor.csv" 2>/dev/null &
    mon=$!
    sleep 1
    ;;
  esac
  "$hb" run --if "$ifname" --clock realtime --duration "$secs" --priority 80 --max-overruns 100% --max-latency 3600 --quiet \
    --out "$work/dds-$mode" "${args[@]}" --controller "$ctl --mission glide --depth 30"
  [ -n "$mon" ] && wait "$mon" 2>/dev/null || true
  read -r p50 p99 max < <(lat_of "$work/dds-$mode")
  echo "DDS $mode: wake latency p50 $p50 us, p99 $p99 us, max $max us"
  eval "p50_$mode=$p50 p99_$mode=$p99"
done
[ -f "$work/monitor.csv" ] && echo "DDS watched: the monitor took $(($(wc -l < "$work/monitor.csv") - 1)) state samples"
awk -v a="$p50_off" -v b="$p50_on" -v c="$p50_watched" -v d="$p99_off" -v e="$p99_on" -v f="$p99_watched" 'BEGIN {
  printf "ratios DDS on / off: p50 %.2f, p99 %.2f; watched / off: p50 %.2f, p99 %.2f (target <= 1.10)\n", b / a, e / d, c / a, f / d }'

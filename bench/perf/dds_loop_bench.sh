#!/usr/bin/env bash
# dds_loop_bench.sh HUGBENCH [SECONDS]
#
# The real-time loop's wake latency (1 ms period, SCHED_FIFO 80) with DDS
# publishing off, on with nobody listening, and on with `hugbench monitor
# --csv` subscribed, one run after the other on this machine (no CAN
# interface needed: the reference controller runs in process, on the
# in-process bus), as ratios against the run with DDS off.  The target is
# <= 1.10: publishing happens in a non-real-time thread fed by a ring.
# DDS stays on loopback when CYCLONEDDS_URI says so (the tests' config):
#   CYCLONEDDS_URI=file://$PWD/tests/dds/cyclonedds-lo.xml bench/perf/dds_loop_bench.sh build/bench/hugbench 30
set -euo pipefail
hb=$1 secs=${2:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
lat_of() { grep "wake latency" "$1/summary.txt" | sed -E 's/.*p50 ([0-9.]+) us, p99 ([0-9.]+) us, max ([0-9.]+) us.*/\1 \2 \3/'; }
for mode in off on watched off2; do
  args=()
  mon=
  case $mode in
  off | off2) args=(--no-dds) ;;
  watched)
    "$hb" monitor --csv --timeout 60 > "$work/monitor.csv" 2>/dev/null &
    mon=$!
    sleep 1
    ;;
  esac
  "$hb" run --clock realtime --duration "$secs" --priority 80 --max-overruns 100% --max-latency 3600 --quiet --out "$work/$mode" \
    "${args[@]}" --reference "--mission glide --depth 30"
  if [ -n "$mon" ]; then wait "$mon" 2>/dev/null || true; fi
  read -r p50 p99 max < <(lat_of "$work/$mode")
  echo "DDS $mode: wake latency p50 $p50 us, p99 $p99 us, max $max us"
  eval "p50_$mode=$p50 p99_$mode=$p99"
done
echo "DDS watched: the monitor took $(($(wc -l < "$work/monitor.csv") - 1)) state samples ($((secs * 50)) published)"
awk -v a="$p50_off" -v a2="$p50_off2" -v b="$p50_on" -v c="$p50_watched" -v d="$p99_off" -v d2="$p99_off2" -v e="$p99_on" -v f="$p99_watched" 'BEGIN {
  printf "ratios against DDS off (first / last run): on p50 %.2f/%.2f p99 %.2f/%.2f; watched p50 %.2f/%.2f p99 %.2f/%.2f (target <= 1.10)\n",
    b / a, b / a2, e / d, e / d2, c / a, c / a2, f / d, f / d2 }'

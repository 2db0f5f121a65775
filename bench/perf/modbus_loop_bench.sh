#!/usr/bin/env bash
# modbus_loop_bench.sh HUGBENCH MODBUS_BENCH [SECONDS]
#
# The real-time loop's wake latency (1 ms, SCHED_FIFO 80; the reference
# controller in process, no CAN interface) without Modbus, then with the
# Modbus server on and a client (modbus_bench) polling every register as
# fast as it can, one run after the other, as ratios (target <= 1.10); and
# the request round trip against a bare libmodbus server in the same run.
set -euo pipefail
hb=$1 mb=$2 secs=${3:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
port=$((20000 + RANDOM % 20000))
lat_of() { grep "wake latency" "$1/summary.txt" | sed -E 's/.*p50 ([0-9.]+) us, p99 ([0-9.]+) us, max ([0-9.]+) us.*/\1 \2 \3/'; }
"$hb" run --clock realtime --duration "$secs" --priority 80 --max-overruns 100% --max-latency 3600 --quiet --no-dds --out "$work/off" \
  --reference "--mission glide --depth 30"
"$hb" run --clock realtime --duration "$secs" --priority 80 --max-overruns 100% --max-latency 3600 --quiet --no-dds --out "$work/on" \
  --reference "--mission glide --depth 30" --modbus-listen "127.0.0.1:$port" &
bench=$!
sleep 1
"$mb" "$port" $((secs - 3)) | tee "$work/mb.txt"
wait "$bench"
read -r a50 a99 amax < <(lat_of "$work/off")
read -r b50 b99 bmax < <(lat_of "$work/on")
echo "Modbus off: wake latency p50 $a50 us, p99 $a99 us, max $amax us"
echo "Modbus on, polled: wake latency p50 $b50 us, p99 $b99 us, max $bmax us"
awk -v a="$a50" -v b="$b50" -v c="$a99" -v d="$b99" 'BEGIN {
  printf "ratios polled / off: p50 %.2f, p99 %.2f (target <= 1.10)\n", b / a, d / c }'

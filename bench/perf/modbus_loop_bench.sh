#!/usr/bin/env bash
# modbus_loop_bench.sh HUGBENCH MODBUS_BENCH [SECONDS]
#
# The real-time loop's wake latency (1 ms, SCHED_FIFO 80; the reference
# controller in process, no CAN interface) without Modbus, then with the
# Modbus server on and a client (modbus_bench) polling every register as
# fast as it can, one run after the other, as ratios (target <= 1.10); and
# the request round trip against a bare libmodbus server in the same run;
# then a third run with a connection storm (modbus_bench --storm: 1000
# connections that send nothing, closed and opened again for the whole
# run) against the Modbus server, its wake latency and overruns as ratios
# to the run without Modbus (the same invocation, one run after the other).
set -euo pipefail
hb=$1 mb=$2 secs=${3:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
port=$((20000 + RANDOM % 20000))
lat_of() { grep "wake latency" "$1/summary.txt" | sed -E 's/.*p50 ([0-9.]+) us, p99 ([0-9.]+) us, max ([0-9.]+) us.*overruns ([0-9]+).*/\1 \2 \3 \4/'; }
# waits (at most 30 s) for the Modbus server's line in the run's output
wait_server() {
  for _ in $(seq 300); do grep -q "Modbus TCP server on" "$1" 2>/dev/null && return 0; sleep 0.1; done
  echo "modbus_loop_bench: no Modbus server in $1" >&2; return 1
}
"$hb" run --clock realtime --duration "$secs" --priority 80 --max-overruns 100% --max-latency 3600 --quiet --no-dds --out "$work/off" \
  --reference "--mission glide --depth 30"
"$hb" run --clock realtime --duration "$secs" --priority 80 --max-overruns 100% --max-latency 3600 --no-dds --out "$work/on" \
  --reference "--mission glide --depth 30" --modbus-listen "127.0.0.1:$port" > "$work/on.txt" &
bench=$!
wait_server "$work/on.txt"
"$mb" "$port" $((secs - 3)) | tee "$work/mb.txt"
wait "$bench"
port2=$((port + 1))
"$hb" run --clock realtime --duration "$secs" --priority 80 --max-overruns 100% --max-latency 3600 --no-dds --out "$work/storm" \
  --reference "--mission glide --depth 30" --modbus-listen "127.0.0.1:$port2" > "$work/storm.txt" &
bench=$!
wait_server "$work/storm.txt"
"$mb" --storm "$port2" $((secs - 3)) 1000 | tee "$work/storm-client.txt"
wait "$bench"
read -r a50 a99 amax aov < <(lat_of "$work/off")
read -r b50 b99 bmax bov < <(lat_of "$work/on")
read -r c50 c99 cmax cov < <(lat_of "$work/storm")
echo "Modbus off: wake latency p50 $a50 us, p99 $a99 us, max $amax us; overruns $aov"
echo "Modbus on, polled: wake latency p50 $b50 us, p99 $b99 us, max $bmax us; overruns $bov"
echo "Modbus on, connection storm: wake latency p50 $c50 us, p99 $c99 us, max $cmax us; overruns $cov"
grep "  Modbus " "$work/storm/summary.txt" || true
awk -v a="$a50" -v b="$b50" -v c="$a99" -v d="$b99" 'BEGIN {
  printf "ratios polled / off: p50 %.2f, p99 %.2f (target <= 1.10)\n", b / a, d / c }'
awk -v a="$a50" -v b="$c50" -v c="$a99" -v d="$c99" -v e="$amax" -v f="$cmax" -v g="$aov" -v h="$cov" 'BEGIN {
  printf "ratios storm / off: p50 %.2f, p99 %.2f, max %.2f; overruns %d / %d\n", b / a, d / c, f / e, h, g }'

#!/bin/sh
# The scenarios that drive the bench power supply (fixtures/scenarios/
# instruments) against the simulated supply hugpsu on a free port of
# 127.0.0.1: verdicts, what the supply was told, the record, determinism,
# and the errors (two jobs on one supply, a supply not there, a bad --psu).
# usage: psu_scenarios.sh HUGBENCH HUGPSU SOURCE_DIR WORK_DIR
set -eu
hb=$1 psu=$2 src=$3 work=$4
scn=$src/fixtures/scenarios/instruments
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$psu" --port 0 --log "$work/psu.log" "$src/fixtures/instruments/psu-sim.yaml" >"$work/psu.out" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
# its ready line ("... on 127.0.0.1:PORT (Modbus TCP ...", printed once it
# listens), polled with a deadline of 30 s
end=$(($(date +%s) + 30))
while ! grep -q "Modbus TCP" "$work/psu.out" 2>/dev/null; do
  kill -0 $pid 2>/dev/null || fail "hugpsu ended before it was ready: $(cat "$work/psu.out")"
  [ "$(date +%s)" -lt $end ] || fail "hugpsu printed no ready line within 30 s: $(cat "$work/psu.out")"
  sleep 0.05
done
port=$(sed -n 's/.* on 127\.0\.0\.1:\([0-9]*\) .*/\1/p' "$work/psu.out")
[ -n "$port" ] || fail "no port in: $(cat "$work/psu.out")"
# this station's supply: the simulated one's description on its port
sed "s/port: 5020/port: $port/" "$src/fixtures/instruments/psu-sim.yaml" >"$work/station-psu.yaml"

echo "== both scenarios (lockstep, then realtime)"
# (the supply is tested, not the host's timing: the real-time scenario's loop
# may fall behind on a loaded machine, which the two limits tolerate here)
"$hb" test --quiet --psu "$work/station-psu.yaml" --out "$work/runs" --max-overruns 100% --max-latency 3600 \
  "$scn/power-cycle-brownout.yaml" "$scn/power-cycle-realtime.yaml" || fail "verdicts not as expected"
for id in power-cycle-brownout power-cycle-realtime; do
  d=$work/runs/$id
  grep -q '"verdict": "pass"' "$d/verdicts.json" || fail "$id: verdict"
  head -1 "$d/telemetry.csv" | grep -q ',psu_output,psu_v,psu_a,board_power$' || fail "$id: columns"
  for ev in board_power_off board_power_on watchdog_trip watchdog_clear; do
    grep -q ",$ev," "$d/events.csv" || fail "$id: no $ev event"
  done
  grep -q "^[0-9.]*,psu,0,0,output," "$d/events.csv" || fail "$id: the output not switched off at the end"
  grep -q "power supply       psu-sim: .* (0 failed" "$d/summary.txt" || fail "$id: summary"
done
# what the supply was told (its log): the brown-outs, the cycle, the last write off
grep -q "holding 0 = 2000 (voltage_setpoint)" "$work/psu.log" || fail "20 V brown-out not sent"
grep -q "holding 0 = 1200 (voltage_setpoint)" "$work/psu.log" || fail "12 V brown-out not sent"
grep -q "holding 0 = 2800 (voltage_setpoint)" "$work/psu.log" || fail "28 V not sent"
grep -q "holding 1 = 1000 (current_limit)" "$work/psu.log" || fail "1 A limit not sent"
tail -1 "$work/psu.log" | grep -q "coil 0 = 0 (output) -> output=off" || fail "the supply is not left off"
# the telemetry's supply columns at the brown-out (lockstep: 12.000 V from 100.1 s)
awk -F, 'NR > 1 && $1 >= 100.1 && $1 <= 101.9 { n++; if ($60 != "12.000" || $62 != 0) bad++ }
         END { exit !(n > 10 && bad == 0) }' "$work/runs/power-cycle-brownout/telemetry.csv" ||
  fail "telemetry at the 12 V brown-out"

echo "== lockstep with a supply is deterministic"
"$hb" test --quiet --psu "$work/station-psu.yaml" --out "$work/again" "$scn/power-cycle-brownout.yaml" >/dev/null ||
  fail "second run"
cmp "$work/runs/power-cycle-brownout/telemetry.csv" "$work/again/power-cycle-brownout/telemetry.csv" ||
  fail "two lockstep runs differ"

echo "== two jobs would share the supply: refused, nothing started"
set +e
"$hb" test -j 2 --psu "$work/station-psu.yaml" --out "$work/j2" "$scn/power-cycle-brownout.yaml" \
  "$scn/power-cycle-realtime.yaml" >"$work/j2.out" 2>&1
rc=$?
set -e
[ $rc -eq 3 ] || fail "-j 2: exit $rc"
grep -q "both drive the bench power supply" "$work/j2.out" || fail "-j 2: $(cat "$work/j2.out")"
[ ! -e "$work/j2" ] || fail "-j 2: something was started"

echo "== a --psu file that does not load"
printf 'format: 1\nname: x\n' >"$work/bad-psu.yaml"
set +e
"$hb" test --psu "$work/bad-psu.yaml" --out "$work/bad" "$scn/power-cycle-brownout.yaml" >"$work/bad.out" 2>&1
rc=$?
set -e
[ $rc -eq 3 ] || fail "bad --psu: exit $rc"
grep -q -- "--psu: $work/bad-psu.yaml" "$work/bad.out" || fail "bad --psu: $(cat "$work/bad.out")"

echo "== the supply is not there"
kill $pid
# (a ThreadSanitizer build of hugpsu may not run its SIGTERM handler: TSan
# defers handlers; after 5 s it is killed outright)
# (polled: its end, with a deadline)
i=0
while grep -qs '^State:[[:space:]]*[RSD]' /proc/$pid/status && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
kill -9 $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
set +e
"$hb" test --psu "$work/station-psu.yaml" --out "$work/gone" "$scn/power-cycle-brownout.yaml" >"$work/gone.out" 2>&1
rc=$?
set -e
[ $rc -eq 6 ] || fail "no supply: exit $rc: $(cat "$work/gone.out")"
grep -q "power supply: .*psu-sim.*127.0.0.1:$port" "$work/gone.out" || fail "no supply: $(cat "$work/gone.out")"
grep -q "ERROR\|error" "$work/gone/junit.xml" || fail "no supply: the report does not say"
echo "OK"

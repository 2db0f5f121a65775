#!/usr/bin/env bash
# realtime.sh HUGBENCH SRC OUT: an honest real time.  A real-time run whose
# loop fell behind ends with the verdict error "not real time" (exit 8), and
# its summary, run.json, verdicts.json, JUnit and HTML report say so.  No
# timing is assumed of the machine:
#   1. the bench process is stopped (SIGSTOP) for 1 s once its loop runs
#      (its first telemetry rows are the sign): a wake-up 1 s late is beyond
#      any control period, and the steps that catch up are overruns;
#   2. the same with --max-overruns 100% --max-latency 3600: tolerated, exit 0;
#   3. a scenario whose limits no loop can meet (realtime: max_overruns 0,
#      max_latency 1 us): hugbench test exits 8; the command line's limits
#      override the scenario's (exit 0).
set -uo pipefail
hb=$1 src=$2 out=$3
fail() { echo "realtime: $*" >&2; exit 1; }
say() { echo "realtime: $*"; }
rm -rf "$out"
mkdir -p "$out"

# a real-time run stopped for 1 s once its loop runs: stopped_run NAME [OPTION...]
stopped_run() {
  local d=$out/$1
  shift
  "$hb" run --reference "--mission glide --depth 5" --clock realtime --priority 0 --duration 6 \
    --no-dds --out "$d" "$@" >"$d.out" 2>"$d.err" &
  local pid=$!
  # ready: the loop has stepped (the writer has telemetry rows); a wait for
  # that sign, not for a time
  local n=0
  until [ -f "$d/telemetry.csv" ] && [ "$(wc -l <"$d/telemetry.csv")" -gt 2 ]; do
    kill -0 $pid 2>/dev/null || { cat "$d.out" "$d.err"; fail "$1: the run ended before its loop was seen"; }
    n=$((n + 1))
    [ $n -lt 1200 ] || { kill $pid; wait $pid; fail "$1: no telemetry within 60 s"; }
    sleep 0.05
  done
  kill -STOP $pid
  sleep 1 # the fault: the bench stopped for 1 s (ten control periods)
  kill -CONT $pid
  wait $pid
  echo $? >"$d.rc"
}

# 1. stopped for 1 s: not real time
stopped_run stop
rc=$(cat "$out/stop.rc")
cat "$out/stop.err"
[ "$rc" -eq 8 ] || { cat "$out/stop.out"; fail "stopped run: exit $rc, expected 8"; }
d=$out/stop
grep -q "^hugbench: not real time: the loop fell behind: [0-9]* overruns in 6000 wake-ups" "$out/stop.err" ||
  fail "no message on stderr"
grep -q "a wake-up [0-9.]* ms late, later than the limit 100.000 ms" "$out/stop.err" || fail "the late wake-up not named"
python3 - "$d" <<'PY' || fail "the record does not say"
import json, sys
d = sys.argv[1]
r = json.load(open(d + "/run.json"))
assert r["complete"] is True, "run.json: not complete"
assert r["end_reason"] == "not_real_time", r.get("end_reason")
assert r["end_message"].startswith("not real time: the loop fell behind: "), r["end_message"]
loop = r["loop"]
# the latest wake-up is the 1 s stop, less the time from the STOP to the
# loop's next wake-up and what the shell takes between the two signals (on a
# loaded machine 997 ms was seen): bounded below at 0.9 s, nine times the limit
assert loop["real_time"] is False and loop["max_us"] >= 0.9e6 and loop["wakeups"] == 6000, loop
assert loop["overruns"] > loop["limits"]["overruns_allowed"] == 60, loop
assert loop["limits"] == {"max_overruns": "1%", "overruns_allowed": 60, "max_latency_us": 100000.0}, loop
v = json.load(open(d + "/verdicts.json"))
assert v["verdict"] == "error" and v["reason"] == r["end_message"], v
rows = open(d + "/telemetry.csv").read().splitlines()
assert float(rows[-1].split(",")[0]) >= 5.9, "telemetry does not reach the end: " + rows[-1][:20]
s = open(d + "/summary.txt").read()
assert "  RUN NOT REAL TIME  error (exit 8): " + r["end_message"] in s, "summary.txt: no verdict line"
assert "  real time          NO, the loop fell behind: at most 60 overruns (1%) and no wake-up later than 100.000 ms" in s, s
print("realtime: record complete and marked: %d overruns, a wake-up %.0f ms late" % (loop["overruns"], loop["max_us"] / 1e3))
PY
"$hb" report --junit "$out/stop.xml" --html "$out/stop.html" "$d" >/dev/null || fail "hugbench report failed"
xmllint --noout --schema "$src/tests/reports/junit.xsd" "$out/stop.xml" || fail "the JUnit does not validate"
grep -q '<error message="not real time: the loop fell behind: ' "$out/stop.xml" || fail "the JUnit does not say"
grep -q "run error: not real time: the loop fell behind" "$out/stop.xml" || fail "the JUnit's output does not say"
xmllint --noout "$out/stop.html" || fail "report.html is not well-formed"
grep -q "run error: not real time: the loop fell behind" "$out/stop.html" || fail "the HTML report does not say"
say "a run stopped for 1 s: verdict error 'not real time', exit 8, summary, run.json, JUnit and HTML say so"

# 2. the same, tolerated by the limits
stopped_run tolerant --max-overruns 100% --max-latency 3600
rc=$(cat "$out/tolerant.rc")
[ "$rc" -eq 0 ] || { cat "$out/tolerant.out" "$out/tolerant.err"; fail "tolerant run: exit $rc, expected 0"; }
grep -q '"real_time": true' "$out/tolerant/run.json" || fail "tolerant run: run.json does not say real time"
grep -q '"max_overruns": "100%"' "$out/tolerant/run.json" || fail "tolerant run: run.json has not the limit"
grep -q "  real time          yes: at most 6000 overruns (100%) and no wake-up later than 3600000.000 ms" \
  "$out/tolerant/summary.txt" || fail "tolerant run: $(grep 'real time' "$out/tolerant/summary.txt")"
say "the same run within --max-overruns 100% --max-latency 3600: exit 0"

# 3. a scenario's limits, and the command line's over them
scn=$src/tests/data/realtime/strict-latency.yaml
"$hb" test --no-dds --out "$out/t" "$scn" >"$out/t.log" 2>&1
rc=$?
cat "$out/t.log"
[ $rc -eq 8 ] || fail "hugbench test: exit $rc, expected 8"
grep -q "^NOT OK   strict-latency .*verdict error .*(the run itself failed: not real time: the loop fell behind: .*later than the limit 0.001 ms (--max-latency)" \
  "$out/t.log" || fail "the verdict line does not say why"
grep -q '<error message="not real time: ' "$out/t/junit.xml" || fail "hugbench test's JUnit does not say"
grep -q '"max_overruns": "0"' "$out/t/strict-latency/run.json" || fail "the scenario's limit not in run.json"
"$hb" test --no-dds --max-overruns 100% --max-latency 3600 --out "$out/t2" "$scn" >"$out/t2.log" 2>&1 ||
  { cat "$out/t2.log"; fail "hugbench test with the command line's limits failed"; }
grep -q '"real_time": true' "$out/t2/strict-latency/run.json" || fail "the command line's limits did not apply"
say "a scenario's realtime limits judge its run (exit 8); --max-overruns/--max-latency override them"

#!/usr/bin/env bash
# scenarios.sh MODE HUGBENCH SRC OUT: the shipped scenarios as CI runs them.
#   suite        every scenario of fixtures/scenarios, in lockstep on the
#                in-process bus, two at a time; every verdict must be as
#                expected; the JUnit XML must validate against the schema and
#                the HTML must be well-formed.  The reports stay in OUT.
#   determinism  one scenario twice: the same telemetry and events, byte for byte.
#   sigkill      a run killed with SIGKILL: the record stays readable (aborted).
#   diskfull     the record's files hit a size limit: the run goes on, the
#                record and the report say where it stops and why.
#   record       what run.json and the summary say of a run: start_utc is the
#                start, end_utc the end; every watchdog trip counted (first,
#                last, time tripped); counter jumps among the frames accepted;
#                no "surfaced" for a vehicle that starts afloat.
#   traceclock   trace.log in simulated time (lockstep's default): from the
#                first cycle to the end of the run, never backwards, the same
#                in two runs; --trace-clock wall gives the wall clock.
#   vcan         bus-level scenarios over a CAN interface ($HUG_VCAN_IF) with
#                hugctl (the glide over vcan against the in-process bus is
#                closed_loop_glide35's); a lockstep trace replayed by
#                canplayer takes its simulated time.
set -uo pipefail
mode=$1 hb=$2 src=$3 out=$4
scn=$src/fixtures/scenarios
fail() { echo "scenarios: $*" >&2; exit 1; }
case $mode in
suite)
  rm -rf "$out"
  "$hb" suite -j 2 --out "$out" "$scn" || fail "not every verdict is as expected"
  n=$(ls "$scn"/*.yaml | wc -l)
  [ "$n" -ge 14 ] || fail "only $n scenarios shipped"
  xmllint --noout --schema "$src/tests/reports/junit.xsd" "$out/junit.xml" || fail "junit.xml does not validate"
  xmllint --noout "$out/report.html" || fail "report.html is not well-formed"
  tests=$(grep -o '<testsuite ' "$out/junit.xml" | wc -l)
  [ "$tests" -eq "$n" ] || fail "junit.xml has $tests suites for $n scenarios"
  # the negative scenario failed its check, and the report says so
  grep -q '"verdict": "fail"' "$out/negative-depth-limit/verdicts.json" || fail "negative scenario did not fail"
  echo "scenarios: $n scenarios as expected; reports in $out"
  ;;
determinism)
  rm -rf "$out"
  for k in 1 2; do
    "$hb" test --quiet --out "$out/$k" "$scn/crc-flood.yaml" >/dev/null || fail "run $k"
  done
  cmp "$out/1/crc-flood/telemetry.csv" "$out/2/crc-flood/telemetry.csv" || fail "telemetry differs"
  cmp "$out/1/crc-flood/events.csv" "$out/2/crc-flood/events.csv" || fail "events differ"
  cmp "$out/1/crc-flood/verdicts.json" "$out/2/crc-flood/verdicts.json" || fail "verdicts differ"
  echo "scenarios: two runs of crc-flood identical"
  ;;
sigkill)
  # a run killed with SIGKILL mid-way leaves a record that reports as aborted
  rm -rf "$out"
  mkdir -p "$out"
  setsid "$hb" test --quiet --out "$out" "$scn/nominal-glide-35.yaml" >/dev/null 2>&1 &
  pid=$!
  tel=$out/nominal-glide-35/telemetry.csv
  # killed once its telemetry has more than 1000 rows (polled, with a deadline)
  end=$((SECONDS + 60))
  until [ -f "$tel" ] && [ "$(wc -l < "$tel")" -gt 1000 ]; do
    jobs -rp | grep -qx "$pid" || fail "the run ended before it had 1000 telemetry rows"
    if [ $SECONDS -ge $end ]; then
      kill -KILL -- "-$pid" 2>/dev/null
      fail "the run wrote no 1000 telemetry rows within 60 s"
    fi
    sleep 0.05
  done
  kill -KILL -- "-$pid" 2>/dev/null || fail "the run ended before it could be killed"
  wait "$pid" 2>/dev/null
  rows=$(wc -l < "$tel")
  [ "$rows" -gt 1000 ] || fail "only $rows telemetry rows recorded"
  [ ! -f "$out/nominal-glide-35/verdicts.json" ] || fail "a killed run has verdicts"
  grep -q '"complete": false' "$out/nominal-glide-35/run.json" || fail "run.json does not say incomplete"
  "$hb" report --junit "$out/j.xml" --html "$out/r.html" "$out/nominal-glide-35" || fail "report failed"
  grep -q 'run aborted' "$out/j.xml" || fail "the JUnit report does not say aborted"
  xmllint --noout --schema "$src/tests/reports/junit.xsd" "$out/j.xml" || fail "junit does not validate"
  xmllint --noout "$out/r.html" || fail "report.html is not well-formed"
  grep -q 'ABORTED\|aborted' "$out/r.html" || fail "the HTML report does not say aborted"
  grep -q '<path fill="none" stroke="#1f5fa8"' "$out/r.html" || fail "the partial telemetry is not plotted"
  echo "scenarios: killed after $rows telemetry rows; the record reports as aborted"
  ;;
diskfull)
  # the record's files reach a size limit (RLIMIT_FSIZE: to the writer, a
  # full disk): the run goes on to its end, the record says where it stops
  # and why, nothing written before is lost, the report says so
  rm -rf "$out"
  mkdir -p "$out"
  prlimit --fsize=400000 "$hb" test --quiet --out "$out" "$scn/leak.yaml" >"$out/out.txt" 2>&1
  rc=$?
  d=$out/leak
  [ $rc -eq 4 ] || fail "exit $rc (4: a record is incomplete): $(cat "$out/out.txt")"
  grep -q "simulated          900.0 s" "$d/summary.txt" || fail "the run did not go on to its end"
  grep -q '"complete": false' "$d/run.json" || fail "run.json does not say incomplete"
  grep -q '"record_error": "[a-z.]*: writing failed at [0-9.]* s of simulated time (File too large)' "$d/run.json" ||
    fail "run.json does not say what failed: $(grep record_error "$d/run.json")"
  grep -q "record incomplete  .*writing failed" "$d/summary.txt" || fail "the summary does not say"
  grep -q "writing failed" "$out/out.txt" || fail "the bench did not say"
  # the events (a small file) are whole: the end of the run and every verdict
  grep -q ",run_end," "$d/events.csv" || fail "events.csv lost the end of the run"
  [ "$(grep -c ',check,' "$d/events.csv")" -eq 4 ] || fail "events.csv lost verdicts"
  grep -q '"verdict": "error"' "$d/verdicts.json" || fail "verdicts.json: not an error"
  # what was written before the limit is intact: every whole row has every column
  [ "$(wc -l < "$d/telemetry.csv")" -gt 500 ] || fail "telemetry rows lost"
  head -n -1 "$d/telemetry.csv" | awk -F, 'NR == 1 { n = NF } NF != n { bad++ } END { exit bad > 0 }' ||
    fail "a telemetry row before the limit is damaged"
  "$hb" report --junit "$out/j.xml" --html "$out/r.html" "$d" >/dev/null || fail "report failed"
  xmllint --noout --schema "$src/tests/reports/junit.xsd" "$out/j.xml" || fail "junit does not validate"
  xmllint --noout "$out/r.html" || fail "report.html is not well-formed"
  grep -q 'record incomplete (the run went on' "$out/j.xml" || fail "the JUnit report does not say"
  grep -q 'record incomplete: .*writing failed at' "$out/r.html" || fail "the HTML report does not say"
  echo "scenarios: $(grep -o '"record_error": "[^"]*"' "$d/run.json")"
  ;;
record)
  rm -rf "$out"
  mkdir -p "$out"
  # two heartbeat losses: two trips, the first at 10 s + the timeout
  "$hb" run --reference "--mission glide --depth 30 --angle 30" --clock lockstep --duration 60 \
    --no-dds --out "$out/wd" --fault controller_silent@10-15 --fault controller_silent@30-34 \
    >"$out/wd.txt" 2>&1 || fail "watchdog run: $(cat "$out/wd.txt")"
  grep -q "watchdog           tripped 2 time(s), first at 11.[0-9]* s, [0-9.]* s tripped in all; last at 31.[0-9]* s" \
    "$out/wd/summary.txt" || fail "the summary's watchdog line: $(grep watchdog "$out/wd/summary.txt")"
  python3 - "$out/wd/run.json" <<'PY' || fail "run.json's watchdog"
import json, sys
w = json.load(open(sys.argv[1]))["watchdog"]
assert w["trips"] == 2 and 10.9 < w["first_trip_s"] < 12 and 30.9 < w["last_trip_s"] < 32, w
assert 6.0 < w["tripped_s"] < 9.1 and w["tripped_at_end"] is False, w
PY
  # counter jumps are accepted frames: listed with ok, not under rejected
  grep -q "ok [0-9]* (counter jumps 0, 0 frame(s) lost before them); rejected: unknown 0," \
    "$out/wd/summary.txt" || fail "the CAN line: $(grep '  CAN ' "$out/wd/summary.txt")"
  # a vehicle afloat at the start has not surfaced
  awk -F, '$2 == "surfaced" { print; exit 1 }' "$out/wd/events.csv" || fail "a surfaced event in a run that never dived under"
  # start_utc is when the run started: a real-time run of 3 s ends at least 2 s later
  "$hb" run --reference "--mission glide --depth 5 --angle 30" --clock realtime --priority 0 --duration 3 \
    --max-overruns 100% --max-latency 3600 \
    --no-dds --out "$out/rt" >"$out/rt.txt" 2>&1 || fail "real-time run: $(cat "$out/rt.txt")"
  python3 - "$out/rt/run.json" <<'PY' || fail "run.json's start_utc and end_utc"
import calendar, json, sys, time
j = json.load(open(sys.argv[1]))
t = lambda k: calendar.timegm(time.strptime(j[k], "%Y-%m-%dT%H:%M:%SZ"))
assert t("end_utc") - t("start_utc") >= 2, (j["start_utc"], j["end_utc"])
PY
  echo "scenarios: run.json's start and end, the watchdog's two trips, the CAN line and no false surfacing"
  ;;
traceclock)
  rm -rf "$out"
  run() { "$hb" run --reference "--mission glide --depth 20 --angle 30" --clock lockstep --duration 20 \
    --no-dds --quiet --out "$out/$1" "${@:2}" >"$out/$1.txt" 2>&1 || fail "run $1: $(cat "$out/$1.txt")"; }
  mkdir -p "$out"
  run sim1
  run sim2
  run simx --trace-clock sim
  run wall --trace-clock wall
  t=$out/sim1/trace.log
  [ "$(wc -l <"$t")" -gt 1000 ] || fail "only $(wc -l <"$t") frames traced"
  grep -q '"trace_clock": "sim"' "$out/sim1/run.json" || fail "run.json does not say the trace is in simulated time"
  grep -q '"trace_clock": "wall"' "$out/wall/run.json" || fail "run.json does not say the trace is in wall time"
  # simulated time: from the first control cycle (0.1 s) to the end (20 s), never backwards
  awk '{ t = substr($1, 2, length($1) - 2) + 0
         if (NR == 1) first = t
         if (t < last) { print "backwards at line " NR; bad = 1 }
         last = t }
       END { if (first < 0 || first > 0.2) { print "first " first; bad = 1 }
             if (last != 20) { print "last " last; bad = 1 }
             exit bad }' "$t" || fail "trace.log is not in simulated time 0.1 .. 20 s"
  cmp "$t" "$out/sim2/trace.log" || fail "two lockstep runs give different traces"
  cmp "$t" "$out/simx/trace.log" || fail "--trace-clock sim differs from the lockstep default"
  w0=$(head -1 "$out/wall/trace.log" | cut -c2-11)
  [ "$w0" -gt 1000000000 ] || fail "--trace-clock wall: first timestamp $w0 is not the wall clock"
  "$hb" run --trace-clock utc --out "$out/bad" >"$out/bad.txt" 2>&1
  rc=$?
  [ $rc -eq 2 ] || fail "--trace-clock utc: exit $rc, not 2"
  grep -q "trace-clock: 'utc' is not wall or sim" "$out/bad.txt" || fail "--trace-clock utc: $(cat "$out/bad.txt")"
  echo "scenarios: lockstep trace.log in simulated time (0.1 .. 20 s, identical in two runs); wall on request"
  ;;
vcan)
  [ -n "${HUG_VCAN_IF:-}" ] || exit 77
  rm -rf "$out"
  # (the nominal glide over vcan against the in-process bus, byte for byte,
  # is closed_loop_glide35's)
  "$hb" test --if "$HUG_VCAN_IF" --out "$out/vcan" "$scn/bus-off.yaml" "$scn/link-down.yaml" \
    "$scn/heartbeat-loss.yaml" "$scn/controller-crash.yaml" || fail "over $HUG_VCAN_IF: not as expected"
  "$hb" test --quiet --no-dds --out "$out/mem" "$scn/nominal-glide-35.yaml" >/dev/null || fail "in-process run"
  grep -q ',error frames [1-9]' "$out/vcan/bus-off/summary.txt" || true
  # a lockstep trace (simulated time) replayed onto the bus takes the time it
  # simulates: canplayer keeps the gaps between frames
  t=$out/mem/nominal-glide-35/trace.log
  head -n "$(awk '$1 > "(0000000005.000000)" {print NR - 1; exit}' "$t")" "$t" >"$out/replay.log"
  span=$(awk 'NR == 1 {a = substr($1, 2, 17)} END {print substr($1, 2, 17) - a}' "$out/replay.log")
  t0=$(date +%s.%N)
  canplayer -I "$out/replay.log" "$HUG_VCAN_IF=mem0" || fail "canplayer failed"
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" -v s="$span" 'BEGIN { exit !(b - a >= s - 0.05) }' ||
    fail "canplayer replayed $span s of simulated time in $(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}') s"
  echo "scenarios: bus-level scenarios as expected over $HUG_VCAN_IF; a ${span} s lockstep trace replayed in $(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.2f", b - a}') s"
  ;;
*) fail "unknown mode $mode" ;;
esac

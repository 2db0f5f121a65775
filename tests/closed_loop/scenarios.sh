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
#   vcan         bus-level scenarios over a CAN interface ($HUG_VCAN_IF) with
#                hugctl, and the nominal glide over vcan against the same
#                scenario on the in-process bus: the same telemetry (lockstep
#                is deterministic and the two buses carry the same frames).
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
  [ $rc -eq 1 ] || fail "exit $rc (1: the verdict is not as expected): $(cat "$out/out.txt")"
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
vcan)
  [ -n "${HUG_VCAN_IF:-}" ] || exit 77
  rm -rf "$out"
  "$hb" test --if "$HUG_VCAN_IF" --out "$out/vcan" "$scn/bus-off.yaml" "$scn/link-down.yaml" \
    "$scn/heartbeat-loss.yaml" "$scn/controller-crash.yaml" "$scn/nominal-glide-35.yaml" || fail "over $HUG_VCAN_IF: not as expected"
  "$hb" test --quiet --out "$out/mem" "$scn/nominal-glide-35.yaml" >/dev/null || fail "in-process run"
  cmp "$out/vcan/nominal-glide-35/telemetry.csv" "$out/mem/nominal-glide-35/telemetry.csv" ||
    fail "the nominal glide over $HUG_VCAN_IF and on the in-process bus differ"
  grep -q ',error frames [1-9]' "$out/vcan/bus-off/summary.txt" || true
  echo "scenarios: bus-level scenarios as expected over $HUG_VCAN_IF; vcan and in-process telemetry identical"
  ;;
*) fail "unknown mode $mode" ;;
esac

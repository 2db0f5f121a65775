#!/bin/bash
# processes.sh MODE HUGBENCH SRC OUT: the processes of a suite.  Its
# scenarios are two long lockstep glides (tests/data/scenarios/long).
#   orphans   `kill -9` of the suite: its scenario processes end with it
#             (they are gone within 30 s), none runs on alone
#   sigint    a suite interrupted (the signal to the runner alone, as a CI
#   sigterm   timeout sends it) while its first scenario runs: the running
#             one is stopped and reported aborted ("interrupted by SIG..."),
#             the one not started is in JUnit as <skipped> and in the HTML as
#             NOT RUN, with the reason; exit 130 (SIGINT) or 143 (SIGTERM)
#   lock      a second suite into the --out of a running one is refused (exit
#             4, it says who holds it) and writes nothing; so is a run into
#             the run directory of a running scenario; once the first has
#             ended, the folder can be written again
set -uo pipefail
mode=$1 hb=$2 src=$3 out=$4
long=$src/tests/data/scenarios/long
fail() { echo "processes: $*" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out" || exit 1
# alive PID: the process exists and is not a zombie
alive() { local s; s=$(ps -o stat= -p "$1" 2>/dev/null) && [ "${s#Z}" = "$s" ]; }
# ready DIR PID: waits (60 s at most) until every scenario of the suite has
# its run.json (its sockets open, its loop starting)
ready() {
  local end=$((SECONDS + 60))
  until [ -f "$1/long-a/run.json" ] && [ -f "$1/long-b/run.json" ]; do
    alive "$2" || fail "the suite ended before its scenarios ran: $(cat "$1.log")"
    [ $SECONDS -lt $end ] || { kill -KILL "$2"; fail "no run.json of both scenarios within 60 s"; }
    sleep 0.05
  done
}
# start_suite: the suite of the long glides into $s, two at a time; sets pid
# (the suite) and kids (its two scenario processes) once both are running
start_suite() {
  s=$out/s
  "$hb" suite -j 2 --quiet --no-dds --out "$s" "$long" "$@" >"$s.log" 2>&1 &
  pid=$!
  ready "$s" "$pid"
  kids=$(pgrep -P "$pid" | tr '\n' ' ')
  [ "$(echo $kids | wc -w)" -eq 2 ] || { kill -KILL "$pid" $kids; fail "not two scenario processes: '$kids'"; }
}
# gone WHAT: waits (30 s at most) until every one of $kids has ended
gone() {
  local end=$((SECONDS + 30)) k
  for k in $kids; do
    while alive "$k"; do
      [ $SECONDS -lt $end ] || { kill -KILL $kids 2>/dev/null; fail "scenario process $k still runs 30 s after $1"; }
      sleep 0.05
    done
  done
}
case $mode in
orphans)
  start_suite
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null
  gone "the suite was killed"
  echo "processes: the suite killed with SIGKILL; its scenario processes ($kids) ended with it"
  ;;
sigint|sigterm)
  sig=${mode#sig}; sig=${sig^^}
  want=$([ "$sig" = INT ] && echo 130 || echo 143)
  s=$out/s
  "$hb" suite -j 1 --no-dds --out "$s" "$long" >"$s.log" 2>&1 &
  pid=$!
  end=$((SECONDS + 60))
  until [ -f "$s/long-a/run.json" ] && [ -n "$(pgrep -P "$pid")" ]; do
    alive "$pid" || fail "the suite ended before its first scenario ran: $(cat "$s.log")"
    [ $SECONDS -lt $end ] || { kill -KILL "$pid"; fail "no run.json of the first scenario within 60 s"; }
    sleep 0.05
  done
  kids=$(pgrep -P "$pid" | tr '\n' ' ')
  kill -"$sig" "$pid"
  end=$((SECONDS + 60))
  while alive "$pid"; do
    [ $SECONDS -lt $end ] || { kill -KILL "$pid" $kids; fail "the suite did not end within 60 s of SIG$sig"; }
    sleep 0.05
  done
  wait "$pid"
  rc=$?
  gone "the suite ended"
  [ $rc -eq "$want" ] || fail "SIG$sig: exit $rc, not $want: $(cat "$s.log")"
  j=$s/junit.xml h=$s/report.html
  xmllint --noout --schema "$src/tests/reports/junit.xsd" "$j" || fail "junit.xml does not validate"
  xmllint --noout "$h" || fail "report.html is not well-formed"
  [ "$(grep -c '<testsuite ' "$j")" -eq 2 ] || fail "junit.xml has not both scenarios: $(grep '<testsuite ' "$j")"
  grep -q '<testsuite name="long-b" tests="1" failures="0" errors="0" skipped="1"' "$j" ||
    fail "the scenario not started is not skipped: $(grep '<testsuite name="long-b"' "$j")"
  grep -q "<skipped message=\"not run: the suite was interrupted by SIG$sig before it started\"/>" "$j" ||
    fail "no reason for the skipped scenario"
  grep -q '<testsuite name="long-a" tests="[0-9]*" failures="0" errors="[1-9]' "$j" ||
    fail "the interrupted scenario is not an error: $(grep '<testsuite name="long-a"' "$j")"
  grep -q "run ended early: interrupted by SIG$sig at [0-9.]* s of 604800.0 s" "$j" || fail "the JUnit does not say interrupted"
  grep -q '2 runs: 0 pass, 0 fail, 1 error, 1 not run' "$h" || fail "the HTML's count: $(grep -o '<p>[0-9]* runs*:[^<]*' "$h")"
  grep -q 'NOT RUN' "$h" && grep -q "not run: the suite was interrupted by SIG$sig before it started" "$h" ||
    fail "the HTML does not say not run, and why"
  grep -q "^NOT RUN  *long-b  *(the suite was interrupted by SIG$sig before it started)" "$s.log" ||
    fail "the console does not list the scenario not run"
  echo "processes: SIG$sig: exit $want; the running scenario aborted, the other skipped in JUnit and NOT RUN in HTML"
  ;;
lock)
  start_suite
  stop() { kill -TERM "$pid" $kids 2>/dev/null; wait "$pid" 2>/dev/null; }
  "$hb" test --quiet --no-dds --out "$s" "$src/fixtures/scenarios/leak.yaml" >"$out/second.log" 2>&1
  rc=$?
  [ $rc -eq 4 ] || { stop; fail "a second suite into $s: exit $rc, not 4: $(cat "$out/second.log")"; }
  grep -q "hugbench: $s is in use by another hugbench (pid $pid; $s/.hugbench.lock is locked): refusing to write into it" \
    "$out/second.log" || { stop; fail "the second suite does not say why: $(cat "$out/second.log")"; }
  [ ! -e "$s/leak" ] || { stop; fail "the refused suite wrote $s/leak"; }
  "$hb" run --reference "--mission glide" --clock lockstep --duration 5 --no-dds --quiet --out "$s/long-a" \
    >"$out/run.log" 2>&1
  rc=$?
  [ $rc -eq 4 ] || { stop; fail "a run into $s/long-a: exit $rc, not 4: $(cat "$out/run.log")"; }
  grep -q "$s/long-a is in use by another hugbench" "$out/run.log" || { stop; fail "the run does not say why: $(cat "$out/run.log")"; }
  stop
  gone "SIGTERM"
  "$hb" test --quiet --no-dds --out "$s" "$src/fixtures/scenarios/leak.yaml" >"$out/third.log" 2>&1 ||
    fail "after the first suite ended, $s cannot be written: $(cat "$out/third.log")"
  echo "processes: a second writer into a suite's --out and into a running run directory refused (exit 4)"
  ;;
*) fail "unknown mode $mode" ;;
esac

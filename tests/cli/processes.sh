#!/bin/bash
# processes.sh MODE HUGBENCH SRC OUT: the processes of a suite.  Its
# scenarios are two long lockstep glides (tests/data/scenarios/long).
#   orphans   `kill -9` of the suite: its scenario processes end with it
#             (they are gone within 30 s), none runs on alone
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

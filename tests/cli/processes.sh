#!/bin/bash
# processes.sh MODE HUGBENCH SRC OUT: the processes of a suite.  Its
# scenarios are two long lockstep glides (tests/data/scenarios/long).
#   orphans   `kill -9` of the suite: its scenario processes end with it
#             (they are gone within 30 s), none runs on alone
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
case $mode in
orphans)
  s=$out/s
  "$hb" suite -j 2 --quiet --no-dds --out "$s" "$long" >"$s.log" 2>&1 &
  pid=$!
  ready "$s" "$pid"
  kids=$(pgrep -P "$pid" | tr '\n' ' ')
  [ "$(echo $kids | wc -w)" -eq 2 ] || { kill -KILL "$pid" $kids; fail "not two scenario processes: '$kids'"; }
  kill -KILL "$pid"
  wait "$pid" 2>/dev/null
  end=$((SECONDS + 30))
  for k in $kids; do
    while alive "$k"; do
      if [ $SECONDS -ge $end ]; then
        kill -KILL $kids 2>/dev/null
        fail "scenario process $k still runs 30 s after the suite was killed"
      fi
      sleep 0.05
    done
  done
  echo "processes: the suite killed with SIGKILL; its scenario processes ($kids) ended with it"
  ;;
*) fail "unknown mode $mode" ;;
esac

#!/usr/bin/env bash
# load.sh MODE HUGBENCH SRC OUT: determinism of lockstep under load.
# The same lockstep scenario (tests/data/load/restarts.yaml: a restart, so
# two start handshakes) runs twice:
#   quiet   nothing else running;
#   loaded  a CPU hog on every core, and the controller stopped (SIGSTOP) at
#           random for up to 3 s at a time, then continued (SIGCONT), from
#           its start to its end.
# telemetry.csv, events.csv, verdicts.json and trace.log must be the same
# byte for byte.  The one thing the wall clock may change is how many
# copies of a waiting BENCH_HEARTBEAT the handshake sent (one every 100 ms
# of wall time until the controller answered); each copy is the same frame
# (alive counter and CRC too), so the traces are compared with the
# repeated lines of a handshake folded into one (uniq).  Nothing else is
# left out: no field of these files holds wall time.
#   inproc  the in-process bus and controller: the bench process itself is
#           what is stopped;
#   vcan    over $HUG_VCAN_IF with hugctl (skipped, 77, without it): hugctl
#           is stopped.
# The stops are the perturbation, not a wait for anything: each run ends by
# itself, and the test waits for its exit.
set -uo pipefail
mode=$1 hb=$2 src=$3 out=$4
scn=$src/tests/data/load/restarts.yaml
fail() { echo "load: $*" >&2; exit 1; }
say() { echo "load: $*"; }

case $mode in
inproc) ifargs=() ;;
vcan)
  [ -n "${HUG_VCAN_IF:-}" ] || { echo "HUG_VCAN_IF is not set: skipped"; exit 77; }
  ifargs=(--if "$HUG_VCAN_IF")
  ;;
*) fail "unknown mode $mode" ;;
esac
rm -rf "$out"
mkdir -p "$out"

hogs=()
stopped=
cleanup() {
  [ -n "$stopped" ] && kill -CONT "$stopped" 2>/dev/null
  for h in "${hogs[@]}"; do kill "$h" 2>/dev/null; done
}
trap cleanup EXIT

# the process to stop under `hugbench test` (pid $1): the run, its child
# (in process), or the hugctl the run started; empty while there is none
target() {
  local run
  run=$(cat /proc/"$1"/task/*/children 2>/dev/null | tr ' ' '\n' | grep -m1 .)
  [ -n "$run" ] || return 0
  if [ "$mode" = inproc ]; then
    echo "$run"
    return 0
  fi
  local c
  for c in $(cat /proc/"$run"/task/*/children 2>/dev/null); do
    [ "$(cat /proc/"$c"/comm 2>/dev/null)" = hugctl ] && { echo "$c"; return 0; }
  done
}

# a random duration in seconds, 0 to $1 ms
rnd() { awk -v r="$RANDOM" -v m="$1" 'BEGIN { printf "%.3f", r / 32767 * m / 1000 }'; }

run() { # NAME: the scenario into $out/NAME
  "$hb" test --quiet --no-dds "${ifargs[@]}" --out "$out/$1" "$scn" >"$out/$1.log" 2>&1
}

run quiet || { cat "$out/quiet.log"; fail "quiet run: not as expected"; }

seed=$(( $(date +%s%N) % 32768 ))
RANDOM=$seed
ncpu=$(nproc)
for _ in $(seq "$ncpu"); do
  sh -c 'while :; do :; done' &
  hogs+=($!)
done
"$hb" test --quiet --no-dds "${ifargs[@]}" --out "$out/loaded" "$scn" >"$out/loaded.log" 2>&1 &
pid=$! # hugbench test; the run is its child, hugctl the run's
stops=0 held=0
while kill -0 "$pid" 2>/dev/null; do
  t=$(target "$pid")
  if [ -z "$t" ]; then # not started yet, or between a kill and a restart
    sleep 0.01
    continue
  fi
  d=$(rnd 3000)
  kill -STOP "$t" 2>/dev/null || continue
  stopped=$t
  stops=$((stops + 1))
  held=$(awk -v a="$held" -v b="$d" 'BEGIN { print a + b }')
  sleep "$d"
  kill -CONT "$t" 2>/dev/null
  stopped=
  sleep "$(rnd 700)"
done
wait "$pid"
rc=$?
cleanup
hogs=()
[ $rc -eq 0 ] || { cat "$out/loaded.log"; fail "loaded run: exit $rc"; }
[ $stops -gt 0 ] || fail "the controller was never stopped"

a=$out/quiet/restarts b=$out/loaded/restarts
for f in telemetry.csv events.csv verdicts.json; do
  cmp "$a/$f" "$b/$f" || fail "$f differs (quiet and loaded, perturbation seed $seed)"
done
uniq "$a/trace.log" >"$out/quiet.trace"
uniq "$b/trace.log" >"$out/loaded.trace"
cmp "$out/quiet.trace" "$out/loaded.trace" || fail "trace.log differs (perturbation seed $seed)"
copies=$(( $(wc -l <"$b/trace.log") - $(wc -l <"$out/loaded.trace") ))
say "$mode: $ncpu hog(s), $stops stop(s) of the $([ "$mode" = inproc ] && echo run || echo controller) totalling ${held} s (seed $seed):" \
  "telemetry ($(wc -l <"$a/telemetry.csv") rows), events, verdicts and trace ($(wc -l <"$out/quiet.trace") frames) identical;" \
  "$copies handshake cop(ies) folded"

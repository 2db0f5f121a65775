#!/bin/bash
# run_exit.sh MODE HUGBENCH OUT: the exit status of `hugbench run` says what
# happened to the run.
#   diskfull   the run directory fills up (a 2 MiB tmpfs, mounted here as root;
#              else RLIMIT_FSIZE): exit 4, the bench says so, no run.json.tmp
#   sigint     a run interrupted by SIGINT: exit 130, "INTERRUPTED" in the
#   sigterm    summary, run.json "complete": false (SIGTERM: exit 143)
set -uo pipefail
mode=$1 hb=$2 out=$3
fail() { echo "run_exit: $*" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out" || exit 1
glide=(run --reference "--mission glide --depth 50" --clock lockstep --no-dds)
case $mode in
diskfull)
  mnt=$out/mnt
  mkdir -p "$mnt"
  how="RLIMIT_FSIZE 400000"
  lim=(prlimit --fsize=400000)
  if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=2m hugbench-full "$mnt" 2>/dev/null; then
    trap 'umount "$mnt"' EXIT
    how="a 2 MiB tmpfs"
    lim=()
  fi
  "${lim[@]}" "$hb" "${glide[@]}" --duration 600 --quiet --out "$mnt/r" >"$out/out.txt" 2>&1
  rc=$?
  [ $rc -eq 4 ] || fail "$how: exit $rc, not 4: $(cat "$out/out.txt")"
  grep -q "the record could not be written in full (exit 4)" "$out/out.txt" || fail "the bench did not say: $(cat "$out/out.txt")"
  [ ! -e "$mnt/r/run.json.tmp" ] || fail "run.json.tmp left behind"
  echo "run_exit: $how: exit 4"
  ;;
sigint|sigterm)
  sig=${mode#sig}; sig=${sig^^}
  want=$([ "$sig" = INT ] && echo 130 || echo 143)
  d=$out/r
  "$hb" "${glide[@]}" --duration 100000 --out "$d" >"$out/out.txt" 2>&1 &
  pid=$!
  # ready: run.json written (every socket open, the loop starts) and 100
  # telemetry rows; polled with a deadline
  end=$((SECONDS + 60))
  until [ -f "$d/run.json" ] && [ -f "$d/telemetry.csv" ] && [ "$(wc -l <"$d/telemetry.csv")" -gt 100 ]; do
    kill -0 "$pid" 2>/dev/null || fail "the run ended before it could be interrupted: $(cat "$out/out.txt")"
    [ $SECONDS -lt $end ] || { kill -KILL "$pid"; wait "$pid"; fail "no 100 telemetry rows within 60 s"; }
    sleep 0.05
  done
  kill -"$sig" "$pid"
  end=$((SECONDS + 60))
  while kill -0 "$pid" 2>/dev/null; do
    [ $SECONDS -lt $end ] || { kill -KILL "$pid"; wait "$pid"; fail "the run did not end within 60 s of SIG$sig"; }
    sleep 0.05
  done
  wait "$pid"
  rc=$?
  [ $rc -eq "$want" ] || fail "SIG$sig: exit $rc, not $want: $(tail -5 "$out/out.txt")"
  grep -q "^  INTERRUPTED        by SIG$sig at [0-9.]* s of 100000.0 s: the run was cut short (exit $want)" "$d/summary.txt" ||
    fail "the summary does not say interrupted: $(head -3 "$d/summary.txt")"
  grep -q "INTERRUPTED        by SIG$sig" "$out/out.txt" || fail "the console does not say interrupted"
  grep -q '"complete": false' "$d/run.json" || fail "run.json does not say incomplete"
  echo "run_exit: SIG$sig: exit $want, the summary says interrupted"
  ;;
*) fail "unknown mode $mode" ;;
esac

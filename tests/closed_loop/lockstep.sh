#!/usr/bin/env bash
# lockstep.sh MODE HUGBENCH HUGCTL SRC OUT: the lockstep protocol at the level
# of a run (fixtures/controller/README.md, "Timing contract").
#   hang   (in process) a controller that stops answering unannounced
#          (controller_hang): the run ends at once, exit 7, with the message,
#          and a complete record that says why (run.json end_reason,
#          verdicts.json verdict error and reason, summary, JUnit, HTML);
#          the same from `hugbench run --fault`.
#   vcan   (over $HUG_VCAN_IF, hugctl) the start handshake with no sleep; a
#          hugctl killed with SIGKILL ends the run at once, naming the
#          signal; a hugctl stopped with SIGSTOP ends it after
#          --lockstep-timeout 2, naming the cycle and the last frames; a
#          second sender (cansend, canplayer) ends a waiting run with a
#          clear error.  Skipped (77) without HUG_VCAN_IF.
set -uo pipefail
mode=$1 hb=$2 ctl=$3 src=$4 out=$5
fail() { echo "lockstep: $*" >&2; exit 1; }
say() { echo "lockstep: $*"; }

# the complete, marked record of runs that ended as an error: records
# DIR REASON [DIR REASON ...] (one python for them all: a program start is
# dear inside User-Mode Linux)
records() {
  python3 - "$@" <<'EOF' || fail "a record is not complete and marked"
import json, sys
args = sys.argv[1:]
for d, reason in zip(args[0::2], args[1::2]):
    r = json.load(open(d + "/run.json"))
    assert r["complete"] is True, d + ": run.json: not complete"
    assert r["end_reason"] == reason, d + ": run.json: end_reason %r" % r.get("end_reason")
    assert r["end_message"], d + ": run.json: no end_message"
    v = json.load(open(d + "/verdicts.json"))
    assert v["verdict"] == "error", d + ": verdicts.json: verdict %r" % v["verdict"]
    assert v["reason"] == r["end_message"], d + ": verdicts.json: reason %r" % v.get("reason")
    ev = open(d + "/events.csv").read().splitlines()
    assert any(",run_end," in e for e in ev), d + ": events.csv: no run_end"
    rows = open(d + "/telemetry.csv").read().splitlines()
    assert rows and rows[-1].count(",") == rows[0].count(","), d + ": telemetry.csv: cut short"
    s = open(d + "/summary.txt").read()
    assert "RUN ENDED          error (exit 7): " + r["end_message"] in s, d + ": summary.txt does not say"
    print("lockstep: %s: record complete, %d telemetry rows, %s" % (d, len(rows) - 1, reason))
EOF
}

# waits (up to 60 s) until FILE has more than N lines
wait_rows() {
  local f=$1 n=$2
  for _ in $(seq 600); do
    [ -f "$f" ] && [ "$(wc -l < "$f")" -gt "$n" ] && return 0
    sleep 0.1
  done
  fail "$f: not $n rows within 60 s"
}

# the controller process the bench (pid $1) started
child_of() {
  local c
  c=$(cat /proc/"$1"/task/*/children 2>/dev/null | tr ' ' '\n' | grep -m1 .)
  [ -n "$c" ] || fail "no controller process under the bench ($1)"
  echo "$c"
}

case $mode in
hang)
  rm -rf "$out"
  mkdir -p "$out"
  scn=$src/tests/data/lockstep/controller-hang.yaml
  "$hb" test --no-dds --lockstep-timeout 2 --out "$out/t" "$scn" >"$out/t.log" 2>&1
  rc=$?
  cat "$out/t.log"
  [ $rc -eq 7 ] || fail "hugbench test: exit $rc, expected 7"
  msg="controller stopped answering at cycle 301 (SIM_TIME 30.100 s): the in-process controller gave no answer; last frames received: 0x100 CTRL_HEARTBEAT at SIM_TIME 30.000 s"
  grep -qF "hugbench: $msg" "$out/t.log" || fail "no message '$msg'"
  grep -q "^NOT OK   controller-hang .*verdict error .*(the run itself failed: controller stopped answering" "$out/t.log" ||
    fail "the verdict line does not say why"
  d=$out/t/controller-hang
  records "$d" controller_stopped_answering
  [ "$(tail -n 1 "$d/telemetry.csv" | cut -d, -f1)" = 30.100 ] || fail "telemetry does not end at 30.1 s"
  xmllint --noout --schema "$src/tests/reports/junit.xsd" "$out/t/junit.xml" || fail "junit.xml does not validate"
  grep -q '<error message="controller stopped answering at cycle 301' "$out/t/junit.xml" || fail "junit.xml does not say"
  xmllint --noout "$out/t/report.html" || fail "report.html is not well-formed"
  grep -q "run ended early: controller stopped answering" "$out/t/report.html" || fail "report.html does not say"
  # hugbench report reads the same from the run directory
  "$hb" report --junit "$out/j.xml" --html "$out/r.html" "$d" >/dev/null || fail "hugbench report failed"
  grep -q '<error message="controller stopped answering at cycle 301' "$out/j.xml" || fail "hugbench report's JUnit does not say"
  # hugbench run, the fault from the command line
  "$hb" run --clock lockstep --reference "--mission glide --depth 50" --fault controller_hang@10-end \
    --lockstep-timeout 2 --duration 60 --no-dds --quiet --out "$out/run" 2>"$out/run.err"
  rc=$?
  cat "$out/run.err"
  [ $rc -eq 7 ] || fail "hugbench run: exit $rc, expected 7"
  grep -q "controller stopped answering at cycle 101 (SIM_TIME 10.100 s)" "$out/run.err" || fail "hugbench run: no message"
  grep -q '"end_reason": "controller_stopped_answering"' "$out/run/run.json" || fail "hugbench run: run.json not marked"
  say "a hung in-process controller ends the run at once, exit 7, the record complete and marked"
  ;;
vcan)
  [ -n "${HUG_VCAN_IF:-}" ] || { echo "HUG_VCAN_IF not set: skipped"; exit 77; }
  if="$HUG_VCAN_IF"
  command -v cansend >/dev/null && command -v canplayer >/dev/null || fail "can-utils missing"
  rm -rf "$out"
  mkdir -p "$out"
  ctlcmd="$ctl --mission glide --depth 100"

  # 1. the start handshake, no sleep: hugctl answers the waiting heartbeat,
  #    the first control step answers SIM_TIME 0.1, nothing is late
  "$hb" run --if "$if" --clock lockstep --duration 20 --no-dds --quiet --out "$out/ok" \
    --controller "$ctlcmd" >"$out/ok.log" 2>&1 || { cat "$out/ok.log"; fail "a short run failed"; }
  grep -q "^0.000,controller_first_heartbeat," "$out/ok/events.csv" || fail "the handshake's heartbeat is not the first at 0.000 s"
  grep -q "200 control cycles (0 answered without every command" "$out/ok/summary.txt" ||
    fail "not every cycle answered in full: $(grep simulated "$out/ok/summary.txt")"
  say "handshake: $(grep simulated "$out/ok/summary.txt")"

  # 2. hugctl killed (SIGKILL): the run ends at once, naming the signal
  "$hb" run --if "$if" --clock lockstep --duration 3000 --no-dds --quiet --out "$out/kill" \
    --controller "$ctlcmd" >"$out/kill.log" 2>&1 &
  pid=$!
  wait_rows "$out/kill/telemetry.csv" 20
  c=$(child_of $pid)
  t0=$(date +%s.%N)
  kill -KILL "$c"
  wait $pid
  rc=$?
  t1=$(date +%s.%N)
  cat "$out/kill.log"
  [ $rc -eq 7 ] || fail "SIGKILL: exit $rc, expected 7"
  grep -q "hugbench: the controller process hugctl was killed by signal 9 (Killed) at cycle [0-9]* (SIM_TIME [0-9.]* s); the run did not stop it" "$out/kill.log" ||
    fail "SIGKILL: the message does not name the signal"
  awk -v a="$t0" -v b="$t1" 'BEGIN { exit !(b - a < 5) }' || fail "SIGKILL: the run took $(awk -v a="$t0" -v b="$t1" 'BEGIN{print b-a}') s to end"
  say "SIGKILL seen in $(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.2f", b-a}') s"

  # 3. hugctl stopped (SIGSTOP, unannounced): the run ends after
  #    --lockstep-timeout, naming the cycle and the last frames
  "$hb" run --if "$if" --clock lockstep --duration 3000 --no-dds --quiet --out "$out/stop" \
    --lockstep-timeout 2 --controller "$ctlcmd" >"$out/stop.log" 2>&1 &
  pid=$!
  wait_rows "$out/stop/telemetry.csv" 20
  c=$(child_of $pid)
  kill -STOP "$c"
  wait $pid
  rc=$?
  cat "$out/stop.log"
  [ $rc -eq 7 ] || fail "SIGSTOP: exit $rc, expected 7"
  grep -q "hugbench: controller stopped answering at cycle [0-9]* (SIM_TIME [0-9.]* s): waited 2\.[0-9] s; last frames received: 0x100 CTRL_HEARTBEAT [0-9.]* s ago, 0x104 THRUSTER_CMD" "$out/stop.log" ||
    fail "SIGSTOP: no message naming the cycle and the last frames"
  kill -0 "$c" 2>/dev/null && fail "SIGSTOP: the controller was left running"

  # 4. a second sender while the run waits (no controller: the start
  #    handshake): cansend, then a canplayer replay
  n=0
  for how in cansend canplayer; do
    n=$((n + 1))
    d=$out/second$n
    "$hb" run --if "$if" --clock lockstep --duration 60 --no-dds --quiet --out "$d" >"$d.log" 2>&1 &
    pid=$!
    for _ in $(seq 600); do [ -f "$d/run.json" ] && break; sleep 0.1; done  # the bus is open
    [ -f "$d/run.json" ] || fail "$how: the run did not start"
    if [ $how = cansend ]; then
      cansend "$if" 200#0010000000000000 || fail "cansend failed"
      want="BENCH_HEARTBEAT 0x200"
    else
      printf '(0.000000) vcan0 210#B4010000EC0B2823\n(0.010000) vcan0 211#5E01000000000000\n' > "$d.trace"
      canplayer -I "$d.trace" "$if=vcan0" || fail "canplayer failed"
      want="IMU_ATTITUDE 0x210"
    fi
    wait $pid
    rc=$?
    cat "$d.log"
    [ $rc -eq 7 ] || fail "$how: exit $rc, expected 7"
    grep -q "hugbench: a second sender on $if: $want was received at SIM_TIME 0.000 s; another bench or a replay is on this bus" "$d.log" ||
      fail "$how: no clear error"
  done
  # 5. a node that talks CAN FD by mistake: while the bench waits for the
  #    handshake, 300 CAN FD frames with BE_CMD's identifier, then hugctl
  #    (started apart, as a board is); the bench counts and reports every
  #    one, and the run itself is not disturbed
  command -v cangen >/dev/null || fail "cangen missing"
  [ "$(cat "/sys/class/net/$if/mtu")" = 72 ] || fail "$if is not CAN FD capable (MTU $(cat "/sys/class/net/$if/mtu"), not 72)"
  d=$out/fd
  "$hb" run --if "$if" --clock lockstep --duration 20 --no-dds --quiet --out "$d" >"$d.log" 2>&1 &
  pid=$!
  for _ in $(seq 600); do [ -f "$d/run.json" ] && break; sleep 0.1; done  # the bus is open
  [ -f "$d/run.json" ] || fail "FD: the run did not start"
  cangen "$if" -f -b -I 101 -L 64 -D i -g 1 -n 300 || fail "cangen -f failed"
  $ctlcmd --if "$if" >"$d.ctl.log" 2>&1 || { cat "$d.ctl.log"; fail "FD: hugctl failed"; }
  wait $pid || { cat "$d.log"; fail "FD: the run failed"; }
  cat "$d.log"
  line=$(grep "^  CAN " "$d/summary.txt")
  fd=$(echo "$line" | sed -n 's/.* fd \([0-9]*\),.*/\1/p')
  ov=$(echo "$line" | sed -n 's/.* rx overflow \([0-9]*\),.*/\1/p')
  [ -n "$fd" ] && [ -n "$ov" ] || fail "FD: no fd or overflow count in: $line"
  [ "$fd" -ge 1 ] && [ $((fd + ov)) -eq 300 ] || fail "FD: fd $fd + rx overflow $ov, not 300: $line"
  grep -q "^0.000,frame_rejected,257,-5,BE_CMD: CAN FD frame," "$d/events.csv" ||
    fail "FD: no frame_rejected event for BE_CMD's CAN FD frame: $(grep frame_rejected "$d/events.csv" | head -3)"
  grep -q "200 control cycles (0 answered without every command" "$d/summary.txt" ||
    fail "FD: the run was disturbed: $(grep simulated "$d/summary.txt")"
  say "CAN FD frames: $fd rejected and reported (fd), $ov lost to the receive queue, the run undisturbed"
  # 6. the real-time clock restarts a crashed controller (controller_crash):
  #    the new one dies with the bench too, when the bench is killed (-9).
  #    The controller is a process that never ends by itself.
  d=$out/restart
  "$hb" run --if "$if" --clock realtime --priority 0 --duration 600 --no-dds --quiet --out "$d" \
    --fault controller_crash@1-1.5 --controller "sh -c 'exec sleep 3600'" >"$d.log" 2>&1 &
  pid=$!
  wait_rows "$d/telemetry.csv" 1
  first=$(child_of $pid)
  again=""
  for _ in $(seq 600); do  # the restart at 1.5 s: a new child
    again=$(cat /proc/"$pid"/task/*/children 2>/dev/null | tr ' ' '\n' | grep -m1 .)
    [ -n "$again" ] && [ "$again" != "$first" ] && break
    kill -0 $pid 2>/dev/null || { cat "$d.log"; fail "restart: the run ended"; }
    sleep 0.1
  done
  [ -n "$again" ] && [ "$again" != "$first" ] || { kill -KILL $pid; fail "restart: no new controller within 60 s"; }
  kill -KILL $pid
  wait $pid 2>/dev/null
  for _ in $(seq 300); do kill -0 "$again" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$again" 2>/dev/null; then
    kill -KILL "$again"
    fail "restart: the restarted controller ($again) outlived the killed bench by 30 s"
  fi
  say "a controller the real-time loop restarted ends with the bench (kill -9)"
  records "$out/kill" controller_exited "$out/stop" controller_stopped_answering \
    "$out/second1" second_sender "$out/second2" second_sender
  say "hugctl killed or stopped, and a second sender, each end the run with exit 7 and say why"
  ;;
*) fail "unknown mode $mode" ;;
esac

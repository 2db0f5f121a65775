#!/bin/sh
# Nothing of a bench run listens beyond loopback unless asked: a real-time
# run with the Modbus server (default address), DDS at its
# defaults (no CYCLONEDDS_URI: the built-in loopback configuration) and the
# in-process controller.  Every TCP socket of the process must be on
# 127.0.0.1; the only UDP sockets bound to all addresses may be Cyclone DDS
# 0.10's two unicast receive sockets (it has no setting to bind them to an
# address: dds/README.md), recognised by their port numbers, and those must
# be bound to the device lo (`ss` shows 0.0.0.0%lo:PORT).
# usage: listen.sh HUGBENCH WORK_DIR
set -eu
hb=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
domain=87
# (the sockets are tested, not the host's timing: a loaded machine may make
# the loop fall behind, which --max-overruns/--max-latency tolerate here)
env -u CYCLONEDDS_URI "$hb" run --clock realtime --priority 0 --duration 6 --dds-domain $domain \
  --max-overruns 100% --max-latency 3600 \
  --reference "--mission glide --depth 30" --modbus-listen 127.0.0.1:0 --out "$work/run" \
  >"$work/out.txt" 2>&1 &
pid=$!
# Every socket of the run is open once it has printed its Modbus server's
# line and written run.json (as incomplete: after the servers and the DDS
# feed started, before the loop; bench/run/README.md).  Polled, with a
# deadline of 30 s (the run lasts 6 s of wall time from its loop's start).
end=$(($(date +%s) + 30))
until grep -q "Modbus TCP server on 127.0.0.1:" "$work/out.txt" && [ -f "$work/run/run.json" ]; do
  if ! kill -0 $pid 2>/dev/null || grep -qs '^State:[[:space:]]*Z' /proc/$pid/status; then
    cat "$work/out.txt"; echo "listen: the run ended before it was ready" >&2; exit 1
  fi
  [ "$(date +%s)" -lt $end ] || { cat "$work/out.txt"; echo "listen: the run was not ready within 30 s (no Modbus line or no run.json)" >&2; kill $pid; exit 1; }
  sleep 0.05
done
[ -d /proc/$pid ] || { cat "$work/out.txt"; echo "listen: the run ended early" >&2; exit 1; }
ls -l /proc/$pid/fd | sed -n 's/.*socket:\[\([0-9]*\)\].*/\1/p' | sort -u >"$work/inodes"
for f in tcp tcp6 udp udp6; do
  awk -v f=$f 'NR > 1 { print f, $2, $4, $10 }' /proc/net/$f
done | awk 'NR == FNR { want[$1] = 1; next } ($4 in want)' "$work/inodes" - >"$work/sockets"
ss -uapn | grep "pid=$pid," >"$work/ss" || true
wait $pid || { cat "$work/out.txt"; echo "listen: the run failed" >&2; exit 1; }
cat "$work/sockets"
[ -s "$work/sockets" ] || { echo "listen: no socket seen" >&2; exit 1; }
bad=0
while read -r kind local state inode; do
  addr=${local%:*}
  port=$((0x${local#*:}))
  case $kind:$addr in
  tcp:0100007F | udp:0100007F) continue ;;          # 127.0.0.1
  tcp6:00000000000000000000000001000000 | udp6:00000000000000000000000001000000) continue ;; # ::1
  esac
  if [ "$kind" = udp ] && [ "$addr" = 00000000 ]; then
    # Cyclone's unicast discovery and data ports: 7400 + 250 d + 10 + 2 i (+ 1)
    k=$((port - 7400 - 250 * domain - 10))
    if [ $k -ge 0 ] && [ $k -le 201 ] && grep -q " 0\.0\.0\.0%lo:$port " "$work/ss"; then
      echo "listen: udp 0.0.0.0%lo:$port is Cyclone DDS's unicast port (participant index $((k / 2))), bound to lo"
      continue
    fi
  fi
  echo "listen: $kind socket on $local (state $state) is not on loopback" >&2
  bad=1
done <"$work/sockets"
grep -q "^tcp 0100007F:[0-9A-F]* 0A" "$work/sockets" || { echo "listen: no Modbus listener on 127.0.0.1" >&2; exit 1; }
[ $bad -eq 0 ]
echo "listen: every socket on loopback (Cyclone's two unicast ports bound to the device lo)"

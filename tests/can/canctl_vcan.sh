#!/usr/bin/env bash
# canctl_vcan.sh HUGBENCH OUT: the CAN controller of a virtual interface
# ($HUG_VCAN_IF, run by the vcan runner; skipped, 77, outside it).
#   1. a run on vcan with --bitrate 500k (the protocol's): the summary says
#      bitrate, state and error counters do not apply; run.json's
#      can_controller says virtual;
#   2. --bitrate 250k, which disagrees with hug.dbc's 500000: refused before
#      anything starts (exit 2), with a clear error;
#   3. a bitrate that is not one: refused (exit 2), naming it.
set -uo pipefail
hb=$1 out=$2
[ -n "${HUG_VCAN_IF:-}" ] || { echo "HUG_VCAN_IF not set: skipped"; exit 77; }
if=$HUG_VCAN_IF
fail() { echo "canctl_vcan: $*" >&2; exit 1; }
rm -rf "$out"
mkdir -p "$out"

# 1. (no controller: the bench runs alone for a second of real time; the
#    host's timing is not what is tested)
"$hb" run --if "$if" --clock realtime --priority 0 --duration 1 --no-dds --bitrate 500k \
  --max-overruns 100% --max-latency 3600 --out "$out/run" >"$out/run.out" 2>"$out/run.err" ||
  { cat "$out/run.out" "$out/run.err"; fail "a run on $if with --bitrate 500k failed"; }
line="  CAN controller     $if is virtual (vcan): bitrate, state and error counters do not apply (--bitrate checked against hug.dbc only)"
grep -qxF "$line" "$out/run/summary.txt" || { cat "$out/run/summary.txt"; fail "the summary does not say it does not apply"; }
python3 - "$out/run/run.json" "$if" <<'PY' || fail "run.json's can_controller"
import json, sys
c = json.load(open(sys.argv[1]))["can_controller"]
assert c == {"interface": sys.argv[2], "kind": "virtual", "link_kind": "vcan",
             "note": "virtual: bitrate, state and error counters do not apply"}, c
PY
echo "canctl_vcan: $if: bitrate, state and error counters do not apply (summary, run.json)"

# 2. a bitrate that disagrees with the DBC's
"$hb" run --if "$if" --clock realtime --duration 1 --no-dds --bitrate 250k --out "$out/bad" \
  >"$out/bad.out" 2>"$out/bad.err"
rc=$?
[ $rc -eq 2 ] || { cat "$out/bad.out" "$out/bad.err"; fail "--bitrate 250k: exit $rc, expected 2"; }
grep -qF 'hugbench: --bitrate 250k: 250000 bit/s disagrees with the protocol'"'"'s 500000 bit/s (can_io/hug.dbc: BA_ "Baudrate" 500000)' \
  "$out/bad.err" || { cat "$out/bad.err"; fail "--bitrate 250k: no clear error"; }
[ ! -e "$out/bad" ] || fail "--bitrate 250k: something was started"
"$hb" test --if "$if" --bitrate 1M --out "$out/t" /nonexistent.yaml >"$out/t.out" 2>&1
rc=$?
[ $rc -eq 2 ] || { cat "$out/t.out"; fail "hugbench test --bitrate 1M: exit $rc, expected 2"; }
grep -q "1000000 bit/s disagrees with the protocol's 500000 bit/s" "$out/t.out" || fail "hugbench test: no clear error"
echo "canctl_vcan: a bitrate other than hug.dbc's is refused before anything starts"

# 3. not a bitrate
"$hb" run --if "$if" --bitrate 500kbit --out "$out/bad2" >"$out/bad2.out" 2>&1
rc=$?
[ $rc -eq 2 ] || fail "--bitrate 500kbit: exit $rc, expected 2"
grep -q "'500kbit' is not a bitrate" "$out/bad2.out" || { cat "$out/bad2.out"; fail "--bitrate 500kbit: no clear error"; }
echo "canctl_vcan: a malformed --bitrate is refused, named"

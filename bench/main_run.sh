#!/usr/bin/env bash
# main_run.sh BUILD_DIR: the README's main job.  One full 35 deg dive-and-climb
# cycle of the reference controller against the bench, in lockstep on virtual
# CAN (natively where the kernel has vcan, else inside User-Mode Linux), then
# the run's summary.  The run directory is BUILD_DIR/run.
set -uo pipefail
build=$(cd "$1" && pwd -P)
src=$(cd "$(dirname "$0")/.." && pwd -P)
rm -rf "$build/run"
HUG_VCAN_LABEL='^vcan-main$' bash "$src/tests/vcan/run-vcan.sh" "$build" > "$build/main-run.log" 2>&1
rc=$?
grep '^vcan: ' "$build/main-run.log" | grep -v 'running /' || true
if [ -f "$build/run/summary.txt" ]; then
  cat "$build/run/summary.txt"
else
  echo "main: the run left no summary; see $build/main-run.log" >&2
  tail -n 30 "$build/main-run.log" >&2
fi
exit $rc

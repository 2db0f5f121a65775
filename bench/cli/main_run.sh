#!/usr/bin/env bash
# main_run.sh BUILD_DIR: the README's main job.  The nominal 35 deg scenario
# (fixtures/scenarios/nominal-glide-35.yaml): one dive-and-climb cycle of the
# reference controller (hugctl) against the bench, in lockstep on virtual CAN
# (natively where the kernel has vcan, else inside User-Mode Linux), then the
# verdicts, the run's summary and the paths of the JUnit and HTML reports.
# The run directory is BUILD_DIR/main/nominal-glide-35.
set -uo pipefail
build=$(cd "$1" && pwd -P)
src=$(cd "$(dirname "$0")/../.." && pwd -P)
rm -rf "$build/main"
HUG_VCAN_LABEL='^vcan-main$' bash "$src/tests/vcan/run-vcan.sh" "$build" > "$build/main-run.log" 2>&1
rc=$?
grep '^vcan: ' "$build/main-run.log" | grep -v 'running /' || true
if [ -f "$build/main/nominal-glide-35/summary.txt" ]; then
  cat "$build/main/nominal-glide-35/summary.txt"
  grep -E '^(OK|NOT OK) |^hugbench: [0-9]+ of|^  (JUnit|HTML) ' "$build/main/test.log"
else
  echo "main: the run left no summary; see $build/main-run.log" >&2
  tail -n 30 "$build/main-run.log" >&2
fi
exit $rc

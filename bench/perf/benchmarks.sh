#!/usr/bin/env bash
# Runs every benchmark of the project and writes reports/BENCHMARKS.md: the
# machine, each figure as the program printed it (medians and ratios against
# a baseline measured in the same run), and the command that reproduces it.
#
#   bench/perf/benchmarks.sh BUILD_DIR [SECONDS]    (or: cmake --build build --target benchmarks)
#
# SECONDS (default 15) is the length of each latency phase.
# HUG_BASELINE_HUGBENCH=PATH (another build's hugbench, e.g. of the revision
# before) is measured beside this one where a benchmark takes a baseline
# binary (the campaign loader).  The vcan
# benchmarks (round trip against a raw echo, lockstep speed over vcan, loop
# latency against cyclictest) run on a vcan interface: natively where the
# kernel can make one, else inside User-Mode Linux (tests/vcan/run-vcan.sh).
# Run it on a machine that is otherwise idle: these machines are shared, and
# a figure is only as good as the quiet around it.
set -uo pipefail
build=$(cd "$1" && pwd)
secs=${2:-15}
src=$(cd "$(dirname "$0")/../.." && pwd)
out=$src/reports/BENCHMARKS.md
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
hb=$build/bench/hugbench
export CYCLONEDDS_URI=file://$src/tests/dds/cyclonedds-lo.xml
tmp=$work/BENCHMARKS.md
failed=0

# section TITLE SHOWN COMMAND...: runs COMMAND (from the top of the
# repository); the report shows SHOWN, the command as a user types it ("" for
# COMMAND itself), and what it printed
section() {
  local title=$1 shown=$2
  shift 2
  [ -n "$shown" ] || shown="$*"
  echo "== $title" >&2
  local t0 t1
  t0=$(date +%s)
  (cd "$src" && "$@") >"$work/out.txt" 2>&1
  local rc=$?
  t1=$(date +%s)
  {
    echo "## $title"
    echo
    echo '```sh'
    echo "$shown" | sed "s|$build|build|g; s|$src/||g; s|$work|\$TMP|g"
    echo '```'
    echo
    echo '```'
    sed "s|$build|build|g; s|$src/||g; s|$work|\$TMP|g" "$work/out.txt" | grep -v '^\s*$' | tail -n 40
    echo '```'
    [ $rc -eq 0 ] || echo "(exit status $rc)"
    echo
    echo "($((t1 - t0)) s)"
    echo
  } >>"$tmp"
  [ $rc -eq 0 ] || failed=1
}

peak_rss() { # the peak resident memory of a command, KiB (getrusage of the child)
  python3 -c 'import resource, subprocess, sys
r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL)
print("peak resident memory: %d KiB (exit %d): %s" % (resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, r.returncode, " ".join(sys.argv[1:])))' "$@"
}

lockstep_speed() { # a full 35 deg cycle in process: simulated s per wall s
  local t0 t1
  t0=$(date +%s.%N)
  "$hb" test --quiet --out "$work/ls" fixtures/scenarios/nominal-glide-35.yaml >/dev/null || return 1
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "lockstep, in-process bus: the nominal 35 deg cycle, 1500 s simulated in %.2f s of wall time: %.0f simulated s per wall s\n", b - a, 1500 / (b - a) }'
  grep -E "^  (simulated|wall time|CAN)" "$work/ls/nominal-glide-35/summary.txt"
}

{
  echo "# Benchmarks"
  echo
  echo "Written by \`bench/perf/benchmarks.sh\` (\`cmake --build build --target benchmarks\`);"
  echo "every figure below is what the program printed, with the command that"
  echo "reproduces it. Speeds and latencies are medians, and ratios against a"
  echo "baseline measured in the same run: on a shared machine a lone absolute"
  echo "time says little."
  echo
  echo "## The machine"
  echo
  echo '```'
  echo "date        $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "revision    $(git -C "$src" describe --always --dirty 2>/dev/null || echo unknown)"
  echo "cpu         $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //') ($(nproc) online)"
  echo "memory      $(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
  echo "kernel      $(uname -sr)"
  echo "compiler    $(${CC:-cc} --version | head -1)"
  echo "build       $(grep -m1 '^CMAKE_BUILD_TYPE' "$build/CMakeCache.txt" | cut -d= -f2)"
  echo "load        $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) at the start"
  echo '```'
  echo
} >"$tmp"

section "Plant step cost, and the factor faster than real time" "" "$build/bench/plant_bench"
section "CAN codec cost against a hand-written codec" "" "$build/bench/can_bench"
section "Allocations in the real-time loop (must be 0)" "build/tests/test_rt   # test_step_does_not_allocate: malloc counted around 2000 steps with faults and the feed on" sh -c "$build/tests/test_rt | grep -E 'allocations|PASSED|FAILED'"
section "Lockstep speed of a full cycle (in-process bus)" "time build/bench/hugbench test fixtures/scenarios/nominal-glide-35.yaml" lockstep_speed
section "Peak resident memory of a full run" "build/bench/hugbench run --clock lockstep --reference '--mission glide --depth 200 --angle 35' --duration 1500 --out \$TMP/rss --quiet   # peak RSS from getrusage(RUSAGE_CHILDREN)" peak_rss "$hb" run --clock lockstep --reference "--mission glide --depth 200 --angle 35" --duration 1500 --out "$work/rss" --quiet
section "Loop wake latency with DDS off, on, watched, off again (real time, in process)" "" bench/perf/dds_loop_bench.sh "$hb" "$secs"
section "Modbus round trip against bare libmodbus; loop latency with a client polling vs without Modbus" "" bench/perf/modbus_loop_bench.sh "$hb" "$build/bench/modbus_bench" "$secs"
section "Campaigns: runs per minute against test --repeat of the same runs; the campaign process's memory over 1000 runs" "" bench/perf/campaign_bench.sh "$hb" 100
section "Campaign loader: campaign list of 1,000 to 100,000 runs x 16 parameters (linear in runs + parameters), against HUG_BASELINE_HUGBENCH if set" "" bench/perf/campaign_load_bench.sh "$hb" "${HUG_BASELINE_HUGBENCH:-}" "$work/campaign-load"
section "DDS round trip against ddsperf (same run)" "CYCLONEDDS_URI=file://$PWD/tests/dds/cyclonedds-lo.xml build/bench/dds_bench 5" "$build/bench/dds_bench" 5
vcan_benchmarks() { # the vcan-bench tests (natively or in UML), their figures
  HUG_VCAN_LABEL='^vcan-bench$' tests/vcan/run-vcan.sh "$build" -V >"$work/vcan.txt" 2>&1
  local rc=$?
  grep -E "can_rtt_bench:|raw echo|bench path|ratio |ratios |lockstep:|bench loop:|cyclictest:|DDS (off|on|watched)|syscalls|using|natively|skipped|tests passed" \
    "$work/vcan.txt" | sed 's/^[0-9]*: //'
  return $rc
}
section "On vcan: round trip against a raw echo, lockstep speed over vcan, loop latency against cyclictest, and with DDS; system calls per lockstep cycle" "HUG_VCAN_LABEL='^vcan-bench\$' tests/vcan/run-vcan.sh build -V   # can_rtt_bench, bench/perf/loop_bench.sh and bench/perf/syscall_bench.sh on vcan0" vcan_benchmarks

mv "$tmp" "$out"
echo "wrote $out" >&2
exit $failed

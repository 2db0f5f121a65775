#!/usr/bin/env bash
# syscall_bench.sh HUGBENCH HUGCTL IFNAME
#
# System calls per control cycle of a lockstep run over a CAN interface:
# hugctl's 35 deg glide mission against the bench (hugbench run --clock
# lockstep --no-dds), traced with strace -f -ff, one file per process and
# thread, counted apart for the bench's loop (its main thread), its other
# threads (the writer, which sleeps and writes at its own pace) and the
# controller.  Under strace the controller may answer a cycle later than the
# loop's 50 ms poll: such a wait costs one more poll and a health check (two
# ioctl), which a run without strace would not make.
# The steady state only: two runs, of 20 and 80 s simulated, and the
# difference of their counts over the 600 cycles between (start-up and
# shut-down cancel out).  Run it on vcan with
#   HUG_VCAN_LABEL='^vcan-bench$' tests/vcan/run-vcan.sh build -R bench_syscalls -V
# Inside User-Mode Linux there is no vDSO: clock_gettime is a system call
# there, as it is not natively; it is counted apart.
#
# HUG_BENCH_BASELINE=DIR (a build directory of another revision): the same
# for DIR/bench/hugbench and DIR/fixtures/controller/hugctl in the same run,
# and the ratios.
set -euo pipefail
hb=$1 ctl=$2 ifname=$3
command -v strace >/dev/null 2>&1 || { echo "strace is not installed: skipped" >&2; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
short=20 long=80 period=0.1

# trace NAME HUGBENCH HUGCTL SECONDS: one traced run; writes NAME.bench and
# NAME.ctl, one system call name a line
trace() {
  local name=$1 b=$2 c=$3 secs=$4 dir=$work/$1
  mkdir -p "$dir"
  strace -f -ff -qq -o "$dir/t" "$b" run --if "$ifname" --clock lockstep --duration "$secs" \
    --no-dds --quiet --out "$dir/run" --controller "$c --mission glide --depth 200 --angle 35" \
    >"$dir/out.txt" 2>&1 || { cat "$dir/out.txt" >&2; return 1; }
  : >"$work/$name.bench"
  : >"$work/$name.threads"
  : >"$work/$name.ctl"
  local f
  for f in "$dir"/t.*; do
    # the controller's process: forked by the bench, then sh -c "exec hugctl";
    # the bench's main thread (the loop) began with its execve; its other
    # threads (the writer) have none
    local side=threads
    if grep -q '^execve("/bin/sh"' "$f"; then
      side=ctl
    elif grep -q '^execve(' "$f"; then
      side=bench
    fi
    # one line a call: name(...; signals (---) and exits (+++) are not calls
    sed -n 's/^\([a-z_0-9]*\)(.*/\1/p' "$f" >>"$work/$name.$side"
  done
  rm -rf "$dir"
}

# per_cycle NAME_SHORT NAME_LONG SIDE: "total poll=N recvmsg=N ..." per cycle
per_cycle() {
  awk -v cycles="$(awk -v a=$short -v b=$long -v p=$period 'BEGIN { print (b - a) / p }')" '
    { d = FILENAME == ARGV[1] ? -1 : 1; n[$1] += d; total += d }
    END {
      printf "%.1f", total / cycles
      for (k in n) if (n[k] != 0) printf " %s=%.2f", k, n[k] / cycles
      printf "\n"
    }' "$work/$1.$3" "$work/$2.$3"
}

measure() { # LABEL HUGBENCH HUGCTL: prints the two sides' figures
  local label=$1
  trace "$label-s" "$2" "$3" $short
  trace "$label-l" "$2" "$3" $long
  for side in bench threads ctl; do
    local line
    line=$(per_cycle "$label-s" "$label-l" $side)
    local total=${line%% *} detail=${line#* }
    # the named calls in a fixed order, the others summed
    local shown="" rest=0 k v
    for k in poll ppoll recvmsg recvmmsg sendmsg sendmmsg sendto write read clock_gettime clock_nanosleep nanosleep ioctl; do
      v=$(tr ' ' '\n' <<<"$detail" | sed -n "s/^$k=//p")
      [ -n "$v" ] && shown="$shown, $k $v"
    done
    rest=$(tr ' ' '\n' <<<"$detail" | awk -F= -v known=" poll ppoll recvmsg recvmmsg sendmsg sendmmsg sendto write read clock_gettime clock_nanosleep nanosleep ioctl " \
      'NF == 2 && index(known, " " $1 " ") == 0 { s += $2 } END { printf "%.2f", s }')
    local who="bench loop"
    [ $side = threads ] && who="bench's other threads (writer)"
    [ $side = ctl ] && who=hugctl
    echo "syscalls $label: $who $total per cycle (${shown#, }, other $rest)"
    eval "total_${label}_$side=$total"
  done
}

echo "syscalls: lockstep over $ifname, hugctl --mission glide, per control cycle of ${period} s: the difference of a ${long} s and a ${short} s run"
measure this "$hb" "$ctl"
if [ -n "${HUG_BENCH_BASELINE:-}" ]; then
  base=$HUG_BENCH_BASELINE
  measure baseline "$base/bench/hugbench" "$base/fixtures/controller/hugctl"
  awk -v a="$total_this_bench" -v b="$total_baseline_bench" -v c="$total_this_ctl" -v d="$total_baseline_ctl" 'BEGIN {
    printf "syscalls ratios this / baseline: bench loop %.2f, hugctl %.2f, both %.2f\n", a / b, c / d, (a + c) / (b + d) }'
fi

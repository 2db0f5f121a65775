#!/usr/bin/env bash
# Soak: one long run of the whole bench -- the plant, the reference
# controller (a sawtooth of 200 m dives that does not end), the writer, the
# live feed on DDS and the Modbus server -- watched from outside: resident
# memory and open file descriptors sampled every few seconds of wall time.
# Prints the figures and checks them: memory flat (the end within 2 MiB of
# the level after the warm-up, the first tenth of the run), the same number
# of descriptors at the end as after the warm-up, the run complete, no
# counter that went backwards (a wrap-around) in the telemetry.
#
#   bench/perf/soak.sh HUGBENCH lockstep 86400 OUT   # 24 simulated hours (~3 min here)
#   bench/perf/soak.sh HUGBENCH realtime 600 OUT     # 10 minutes of real time
#
# The record is kept small: one telemetry row per simulated second, no CAN
# trace (--trace none).  Exit 0 when every check holds.
set -uo pipefail
hb=$1 clock=$2 dur=$3 out=$4
# OUT is the soak's own: an existing OUT is emptied only when an earlier
# soak made it (its marker file), never a folder of the user's
if [ -e "$out" ] && [ ! -f "$out/.hugbench-soak" ]; then
  echo "soak: $out exists and is not a soak's folder (no .hugbench-soak): give a new OUT" >&2
  exit 2
fi
rm -rf "$out"
mkdir -p "$out" && : > "$out/.hugbench-soak"
# memory and descriptors are soaked, not the host's timing: the loop may fall
# behind on a loaded machine (its latency is reported, not judged)
args=(run --clock "$clock" --duration "$dur" --priority 0 --telemetry-rate 1 --trace none
  --max-overruns 100% --max-latency 3600
  --reference "--mission glide --depth 200 --angle 35 --cycles 1000"
  --modbus-listen 127.0.0.1:0 --dds-domain 88 --out "$out/run")
# Under AddressSanitizer, freed memory waits in a quarantine (up to 256 MiB)
# that fills over the whole run: resident memory grows with it, not with the
# bench.  HUG_SOAK_SANITIZED=1 (the sanitizer build's soak) turns the
# quarantine off for this run, so memory measures the bench; LeakSanitizer
# still checks at the exit, and use after free is the other tests' to find.
# "Flat" is the end within 2 MiB of the level after the warm-up.  ASan's own
# allocator, even without its quarantine, keeps caches per size class and
# thread that go on filling for a while after the warm-up (about 2 MiB in
# two simulated hours, where the plain build stays within a page): under
# the sanitizer the bound is 4 MiB, still far below a leak of the run's
# rates (a sample or a frame lost per cycle: megabytes a minute).
slack=2048
if [ "${HUG_SOAK_SANITIZED:-}" = 1 ]; then
  export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=0:thread_local_quarantine_size_kb=0"
  slack=4096
  echo "soak: sanitizer build: ASAN_OPTIONS=$ASAN_OPTIONS; memory bound $slack KiB"
fi
"$hb" "${args[@]}" >"$out/stdout.txt" 2>"$out/stderr.txt" &
pid=$!
t0=$(date +%s.%N)
since() { awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }
echo "wall_s,rss_kib,fds,threads" >"$out/soak.csv"
while [ -d "/proc/$pid" ] && ! grep -qs '^State:[[:space:]]*Z' "/proc/$pid/status"; do
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null)
  thr=$(awk '/^Threads:/ {print $2}' "/proc/$pid/status" 2>/dev/null)
  fds=$(ls "/proc/$pid/fd" 2>/dev/null | wc -l)
  [ -n "$rss" ] && echo "$(since),$rss,$fds,$thr" >>"$out/soak.csv"
  sleep 2
done
wait $pid
rc=$?
wall=$(since)
fail=0
check() { if eval "$1"; then echo "  ok    $2"; else echo "  FAIL  $2"; fail=1; fi; }
n=$(($(wc -l <"$out/soak.csv") - 1))
[ "$n" -ge 3 ] || { echo "soak: only $n samples"; cat "$out/stderr.txt"; exit 1; }
warm=$((n / 10 + 1))
read -r rss_w fds_w <<<"$(awk -F, -v k=$((warm + 1)) 'NR == k {print $2, $3}' "$out/soak.csv")"
read -r rss_e fds_e <<<"$(tail -1 "$out/soak.csv" | awk -F, '{print $2, $3}')"
rss_max=$(awk -F, 'NR > 1 && $2 > m {m = $2} END {print m}' "$out/soak.csv")
rss_1=$(awk -F, 'NR == 2 {print $2}' "$out/soak.csv")
sim=$(sed -n 's/^  simulated *\([0-9.]*\) s.*/\1/p' "$out/run/summary.txt")
echo "soak ($clock, $dur s simulated, $(printf %.0f "$wall") s of wall time, $n samples):"
echo "  resident memory  first sample $rss_1 KiB, after warm-up $rss_w KiB, end $rss_e KiB, max $rss_max KiB"
echo "  descriptors      after warm-up $fds_w, end $fds_e"
grep -E "^  (simulated|cycles|wake latency|CAN|Modbus|writer overrun|record)" "$out/run/summary.txt"
check "[ $rc -eq 0 ]" "the run completed (exit $rc)"
check "[ \"${sim%.*}\" -ge $((${dur%.*} - 1)) ]" "simulated $sim s of $dur s"
check "[ $((rss_e - rss_w)) -le $slack ]" "memory flat: end - warm-up = $((rss_e - rss_w)) KiB (<= $slack)"
check "[ $fds_e -le $fds_w ]" "no descriptor leaked ($fds_w -> $fds_e)"
check "grep -q '\"complete\": true' \"$out/run/run.json\"" "run.json complete"
# counters that only grow: never backwards from one telemetry row to the next
check "awk -F, 'NR > 2 && \$1 < t {bad++} {t = \$1} END {exit bad > 0}' \"$out/run/telemetry.csv\"" \
  "simulated time monotonic over $(($(wc -l <"$out/run/telemetry.csv") - 1)) rows"
check "! grep -q 'writer overrun' \"$out/run/summary.txt\"" "no record lost to the writer"
exit $fail

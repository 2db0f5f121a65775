#!/bin/sh
# Runs one fuzz target from its seed corpus for SECONDS; fails on a crash,
# a sanitizer report, a broken oracle (abort) or a timeout of one input.
# New inputs go to WORK/corpus (the seed folder is read only), a crashing
# input to WORK/artifacts/.  usage: run.sh FUZZER SEEDS WORK SECONDS
set -eu
fz=$1 seeds=$2 work=$3 secs=$4
if [ ! -x "$fz" ]; then
  echo "$fz: not built (see the test fuzz_build)" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
set +e
"$fz" -seed=1 -max_total_time="$secs" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" "$work/corpus" "$seeds" >"$work/log" 2>&1
rc=$?
set -e
grep -E "^(INFO: Seed|#[0-9]+ *DONE|stat::number_of_executed_units|stat::peak_rss_mb|stat::new_units_added)" "$work/log" || true
if [ $rc -ne 0 ]; then
  tail -n 60 "$work/log"
  echo "$(basename "$fz"): FAILED (exit $rc); the input is in $work/artifacts/" >&2
  exit 1
fi
echo "$(basename "$fz"): $(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log") executions in ${secs} s, corpus $(ls "$work/corpus" | wc -l) new + $(ls "$seeds" | wc -l) seeds, no finding"

#!/usr/bin/env bash
# The single-node Slurm cluster of cluster.sh runs a campaign's shape of work:
# an 8-task job array with sbatch --wait (every task's output there), a
# running job cancelled with scancel, and a job whose payload fails reported
# failed (sbatch --wait's exit status, scontrol's ExitCode).
# Exit 77 (skipped) where Slurm or munge is not installed.
set -euo pipefail

HERE="$(cd "$(dirname "$0")" && pwd -P)"
CLUSTER="$HERE/cluster.sh"
TIMEOUT="${HUG_SLURM_TIMEOUT:-60}"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

now() { date +%s; }

DIR="$(mktemp -d /tmp/hug-slurm.XXXXXX)"
cleanup() {
  local rc=$?
  "$CLUSTER" stop "$DIR/cluster" || rc=1
  if [ "$rc" -eq 0 ] || [ "$rc" -eq 77 ]; then
    rm -rf "$DIR"
  else
    echo "kept for inspection: $DIR" >&2
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM HUP

t0="$(now)"
"$CLUSTER" start "$DIR/cluster"
eval "$("$CLUSTER" env "$DIR/cluster")"
WORK="$DIR/work"
mkdir -p "$WORK"

# scontrol's value of FIELD for job ID ("" once the job is unknown).
job_field() {
  scontrol show job "$1" 2>/dev/null | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n1
}

# Waits until job ID's state is one of the given ones; at most TIMEOUT s.
wait_state() {
  local id="$1" deadline=$(($(now) + TIMEOUT)) state="" want
  shift
  while [ "$(now)" -lt "$deadline" ]; do
    state="$(job_field "$id" JobState)"
    for want in "$@"; do
      [ "$state" = "$want" ] && return 0
    done
    sleep 0.2
  done
  fail "job $id still ${state:-unknown} after ${TIMEOUT}s (wanted $*)"
}

# 1. A job array: every task writes its index to its own file.
cat >"$WORK/task.sh" <<'EOF'
#!/bin/sh
echo "$SLURM_ARRAY_TASK_ID" >"task.$SLURM_ARRAY_TASK_ID.out"
EOF
t1="$(now)"
sbatch --quiet --wait --array=0-7 --chdir="$WORK" --output=/dev/null \
  --job-name=array "$WORK/task.sh" || fail "sbatch --wait of the array: exit $?"
for i in 0 1 2 3 4 5 6 7; do
  [ -f "$WORK/task.$i.out" ] || fail "task $i wrote no output"
  [ "$(cat "$WORK/task.$i.out")" = "$i" ] || fail "task $i wrote '$(cat "$WORK/task.$i.out")'"
done
echo "array: 8 tasks done in $(($(now) - t1)) s"

# 2. A job that would run for ten minutes, cancelled once it runs.
cat >"$WORK/long.sh" <<'EOF'
#!/bin/sh
echo started >long.out
exec sleep 600
EOF
id="$(sbatch --parsable --chdir="$WORK" --output=/dev/null --job-name=long "$WORK/long.sh")"
wait_state "$id" RUNNING
scancel "$id" || fail "scancel $id: exit $?"
wait_state "$id" CANCELLED
[ -f "$WORK/long.out" ] || fail "the cancelled job never started its payload"
echo "scancel: job $id cancelled while running"

# 3. A payload that exits 3: sbatch --wait exits 3, scontrol says FAILED 3:0.
cat >"$WORK/fail.sh" <<'EOF'
#!/bin/sh
exit 3
EOF
rc=0
sbatch --quiet --wait --chdir="$WORK" --output=/dev/null --job-name=fail "$WORK/fail.sh" || rc=$?
[ "$rc" -eq 3 ] || fail "sbatch --wait of a payload exiting 3 exited $rc"
id="$(sbatch --parsable --chdir="$WORK" --output=/dev/null --job-name=fail "$WORK/fail.sh")"
wait_state "$id" FAILED COMPLETED
[ "$(job_field "$id" JobState)" = FAILED ] || fail "job $id: $(job_field "$id" JobState), not FAILED"
[ "$(job_field "$id" ExitCode)" = 3:0 ] || fail "job $id: ExitCode $(job_field "$id" ExitCode), not 3:0"
echo "failure: sbatch --wait exited 3, job $id FAILED with ExitCode 3:0"

echo "PASS in $(($(now) - t0)) s"

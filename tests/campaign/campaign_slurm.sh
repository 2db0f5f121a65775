#!/usr/bin/env bash
# campaign_slurm.sh HUGBENCH SOURCE_DIR
# Campaigns on a single-node Slurm cluster (tests/slurm/cluster.sh):
#  1. tests/campaign/local.yaml with --slurm: its merged campaign.json is the
#     same bytes as the local -j 2 one;
#  2. the same with --no-wait, one array task cancelled (scancel) while it
#     runs (a gate in the runner holds its first run until the test has seen
#     the task RUNNING in squeue and cancelled it): collect reports the
#     partial campaign (its runs missing, exit 1); resume --slurm runs only
#     those and the campaign.json is again the local one;
#  3. a run whose test dies by SIGSEGV is an error with its reason, the
#     others pass;
#  4. hostile paths and values: run from and into a folder whose name holds
#     a blank, a % and both quotes, the campaign passes (the script's
#     #SBATCH lines quoted, % doubled; each task's output in DIR/slurm); a
#     DIR with a newline or a backslash is refused before anything is
#     submitted (exit 4); --partition and --time with a newline: exit 2; a
#     campaign id with a newline (refused by the loader, exit 3, or kept off
#     any line of its own): nothing the user did not write runs (no INJECTED
#     file anywhere);
#  5. Slurm unreachable (SLURM_CONF of the stopped cluster; no sbatch on
#     PATH): nothing submitted, the message, exit 9.
# Exit 77 (skipped) where Slurm or munge is not installed.
set -uo pipefail
hb=$1 src=$2
CLUSTER="$src/tests/slurm/cluster.sh"
command -v sbatch >/dev/null && command -v slurmctld >/dev/null && command -v munged >/dev/null ||
  { echo "campaign_slurm: Slurm or munge not installed: skipped"; exit 77; }
DIR="$(mktemp -d /tmp/hug-camp-slurm.XXXXXX)"
cleanup() {
  local rc=$?
  "$CLUSTER" stop "$DIR/cluster" >/dev/null 2>&1 || rc=1
  if [ "$rc" -eq 0 ] || [ "$rc" -eq 77 ]; then rm -rf "$DIR"; else echo "kept for inspection: $DIR" >&2; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM HUP
st=0
fail() { echo "campaign_slurm: FAIL: $*"; st=1; }
now() { date +%s; }
# Waits (polling, at most 60 s) until the command succeeds.
wait_for() {
  local deadline=$(($(now) + 60))
  until "$@"; do
    [ "$(now)" -lt "$deadline" ] || return 1
    sleep 0.2
  done
}
cd "$src" || exit 1
camp=tests/campaign/local.yaml

"$CLUSTER" start "$DIR/cluster" >"$DIR/cluster.log" 2>&1 || { cat "$DIR/cluster.log"; exit 1; }
eval "$("$CLUSTER" env "$DIR/cluster")"

# the local reference
"$hb" campaign run "$camp" --out "$DIR/local" -j 2 --quiet >/dev/null 2>&1 || fail "local -j 2: exit $?"

# 1. the whole campaign on Slurm
"$hb" campaign run "$camp" --out "$DIR/s1" --slurm --shards 4 >"$DIR/s1.out" 2>&1 || fail "--slurm: exit $? ($(tail -3 "$DIR/s1.out"))"
grep -q '^#SBATCH --array=0-3$' "$DIR/s1/campaign.sbatch" || fail "campaign.sbatch has no --array=0-3"
cmp "$DIR/local/campaign.json" "$DIR/s1/campaign.json" || fail "--slurm campaign.json differs from -j 2's"

# 2. one array task cancelled while it runs; collect; resume
gate="$DIR/gate"
mkfifo "$gate.fifo"
first_seed=$("$hb" campaign list "$camp" | head -n1 | cut -f2)
cat >"$DIR/gated.sh" <<SH
#!/bin/sh
# holds the campaign's first run until the fifo is written (never: it is cancelled)
case " \$* " in *" --seed $first_seed "*) : >"$gate.started"; timeout 90 sh -c 'read x <"\$0"' "$gate.fifo" ;; esac
exec "$hb" "\$@"
SH
chmod +x "$DIR/gated.sh"
"$hb" campaign run "$camp" --out "$DIR/s2" --slurm --shards 2 --no-wait --runner "$DIR/gated.sh" >"$DIR/s2.out" 2>&1 ||
  fail "--no-wait: exit $?"
job=$(sed -n 's/.*submitted job \([0-9]*\).*/\1/p' "$DIR/s2.out")
[ -n "$job" ] || fail "no job id in: $(cat "$DIR/s2.out")"
task_state() { squeue -h -j "${job}_0" -o %T 2>/dev/null | head -n1; }
wait_for test -e "$gate.started" || fail "the gated run never started"
wait_for eval '[ "$(task_state)" = RUNNING ]' || fail "task ${job}_0 not RUNNING: $(task_state)"
scancel "${job}_0" || fail "scancel ${job}_0"
wait_for eval '[ -z "$(squeue -h -j "$job" -o %i 2>/dev/null)" ]' || fail "job $job still queued"
"$hb" campaign collect "$DIR/s2" >"$DIR/collect.out" 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "collect of a partial campaign: exit $rc, not 1"
verdicts() { /usr/bin/python3 -c 'import json, sys; print(" ".join(r["verdict"] for r in json.load(open(sys.argv[1]))["runs"]))' "$1"; }
v=$(verdicts "$DIR/s2/campaign.json")
miss=$(echo "$v" | tr ' ' '\n' | grep -c '^missing$')
pass=$(echo "$v" | tr ' ' '\n' | grep -c '^pass$')
err=$(echo "$v" | tr ' ' '\n' | grep -c '^error$')
# the cancelled task's runs: its running one killed (an error), the rest missing
[ "$miss" -ge 1 ] && [ "$pass" -ge 24 ] && [ $((miss + pass + err)) -eq 48 ] ||
  fail "partial campaign: $pass pass, $miss missing, $err error (want 24 or more passed, the rest missing or error)"
grep -Eq '"reason": "(hugbench test died by SIGTERM|no complete record \(hugbench test exit 143)' "$DIR/s2/campaign.json" ||
  [ "$err" -eq 0 ] || fail "the cancelled run's reason is not its SIGTERM"
miss=$((miss + err))
grep -q '"set-short": {' "$DIR/s2/campaign.json" || fail "no pass rate per scenario"
"$hb" campaign resume "$DIR/s2" --slurm --runner "$hb" >"$DIR/resume.out" 2>&1 || fail "resume --slurm: exit $? ($(tail -3 "$DIR/resume.out"))"
grep -q "resume: $miss of 48 run(s) to run again" "$DIR/resume.out" || fail "resume did not run just the $miss missing: $(head -2 "$DIR/resume.out")"
cmp "$DIR/local/campaign.json" "$DIR/s2/campaign.json" || fail "resumed campaign.json differs from -j 2's"

# 3. a run that dies by SIGSEGV
cat >"$DIR/segv.sh" <<SH
#!/bin/sh
# the run at 0.7 m dies by SIGSEGV, the others run
case " \$* " in *"initial.depth=0.7 m"*) kill -SEGV \$\$ ;; esac
exec "$hb" "\$@"
SH
chmod +x "$DIR/segv.sh"
"$hb" campaign run tests/campaign/crash.yaml --out "$DIR/s3" --slurm --runner "$DIR/segv.sh" >"$DIR/s3.out" 2>&1
rc=$?
[ "$rc" -eq 1 ] || fail "a campaign with a crashed run: exit $rc, not 1"
/usr/bin/python3 - "$DIR/s3/campaign.json" <<'PY' || fail "the crashed run is not recorded as such"
import json, sys
runs = {r["values"][0]["set"]: r for r in json.load(open(sys.argv[1]))["runs"]}
assert runs["0.7 m"]["verdict"] == "error", runs["0.7 m"]
assert "SIGSEGV" in runs["0.7 m"]["reason"], runs["0.7 m"]["reason"]
assert runs["0.5 m"]["verdict"] == "pass" and runs["0.6 m"]["verdict"] == "pass"
PY
xmllint --noout --schema "$src/tests/reports/junit.xsd" "$DIR/s3/junit.xml" 2>/dev/null || fail "junit.xml does not validate"
grep -q '<error message="hugbench test died by SIGSEGV' "$DIR/s3/junit.xml" || fail "junit.xml has no error for the crash"

# 4. hostile paths and values
weird="$DIR/a b%x'q\"z"
mkdir -p "$weird" || fail "cannot make $weird"
(cd "$weird" && "$hb" campaign run "$src/tests/campaign/crash.yaml" --out "$weird/c" --slurm --partition hug --time 10:00 --quiet) >"$DIR/w.out" 2>&1 ||
  fail "a DIR with a blank, a % and quotes: exit $? ($(tail -3 "$DIR/w.out"))"
grep -q '^#SBATCH --output="[^"]*/a b%%x'"'"'q\\"z/c/slurm/%A_%a.out"$' "$weird/c/campaign.sbatch" ||
  fail "the output line is not quoted with % doubled: $(grep output "$weird/c/campaign.sbatch")"
[ "$(ls "$weird/c/slurm" | grep -c '^[0-9]*_[0-9]*\.out$')" -eq 3 ] || fail "no output of each task in DIR/slurm: $(ls "$weird/c/slurm")"
grep -q '"verdict": "pass"' "$weird/c/campaign.json" || fail "a DIR with a blank, a % and quotes: no run passed"
nl='
'
jobs_before=$(squeue -h -o %i | wc -l)
for bad in "$DIR/new${nl}line" "$DIR/back\\slash"; do
  "$hb" campaign run "$camp" --out "$bad" --slurm >"$DIR/b.out" 2>&1
  rc=$?
  [ "$rc" -eq 4 ] || fail "DIR $(printf '%s' "$bad" | tr '\n' '|'): exit $rc, not 4"
  grep -q 'cannot go into an #SBATCH line; nothing was submitted' "$DIR/b.out" || fail "DIR with a newline: $(cat "$DIR/b.out")"
  [ ! -e "$bad" ] || fail "DIR $(printf '%s' "$bad" | tr '\n' '|'): made (and written)"
done
for opt in "--partition=hug${nl}touch INJECTED" "--time=10${nl}touch INJECTED"; do
  "$hb" campaign run "$camp" --out "$DIR/o" --slurm "$opt" >"$DIR/o.out" 2>&1
  rc=$?
  [ "$rc" -eq 2 ] || fail "$(printf '%s' "$opt" | tr '\n' '|'): exit $rc, not 2"
  [ ! -e "$DIR/o" ] || fail "$(printf '%s' "$opt" | tr '\n' '|'): DIR was written"
done
[ "$(squeue -h -o %i | wc -l)" -eq "$jobs_before" ] || fail "a refused campaign submitted a job"
printf 'format: 1\nid: "x\\ntouch INJECTED #"\nseed: 5\nscenarios: [%s]\n' "$src/tests/set/short.yaml" >"$weird/id.yaml"
(cd "$weird" && "$hb" campaign run id.yaml --out "$weird/i" --slurm --quiet) >"$DIR/i.out" 2>&1
rc=$?
[ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || fail "an id with a newline: exit $rc, not 0 or 3 ($(tail -3 "$DIR/i.out"))"
inj=$(find "$DIR" "$src" -maxdepth 1 -name INJECTED; find "$DIR" -name INJECTED)
[ -z "$inj" ] || fail "a line the user did not write ran: $inj"

# 5. Slurm unreachable
conf=$SLURM_CONF
"$CLUSTER" stop "$DIR/cluster" >/dev/null 2>&1
"$hb" campaign run "$camp" --out "$DIR/s4" --slurm >"$DIR/s4.out" 2>&1
rc=$?
[ "$rc" -eq 9 ] || fail "controller down: exit $rc, not 9"
grep -q 'Slurm is not reachable: sbatch failed.*nothing was submitted' "$DIR/s4.out" || fail "controller down: $(cat "$DIR/s4.out")"
[ ! -e "$DIR/s4/runs" ] || fail "controller down: runs were made"
PATH=/nonexistent SLURM_CONF=$conf "$hb" campaign run "$camp" --out "$DIR/s5" --slurm >"$DIR/s5.out" 2>&1
rc=$?
[ "$rc" -eq 9 ] || fail "no sbatch: exit $rc, not 9"
grep -q 'sbatch is not installed' "$DIR/s5.out" || fail "no sbatch: $(cat "$DIR/s5.out")"
[ "$st" -eq 0 ] && echo "campaign_slurm: --slurm equals -j 2; a cancelled task's runs missing in collect, resumed to the same campaign.json; a SIGSEGV run an error; a DIR with a blank, % and quotes runs, one with a newline or a backslash and option values with newlines are refused, nothing injected runs; unreachable Slurm exit 9"
exit "$st"

#!/bin/sh
# guards.sh HUGBENCH SOURCE_DIR WORK CASE
# What a campaign must refuse, or do safely, with hostile input; one CASE a
# ctest (tests/campaign/CMakeLists.txt):
#  escape     campaign list and run print ids and grid values through the
#             terminal escape (no ESC, BEL or other control byte reaches it)
#  deep       from a working directory of exactly 1103 bytes, run --out c:
#             the folder and the user's file stay, every run gets its folder;
#             resume leaves alone a run folder the runner did not make
#  lock       a second run (and resume --runner) into a DIR in use: exit 4,
#             campaign.plan unchanged byte for byte
#  shard      K/N that overflow or are out of range: exit 2, no crash
#  inputs     a scenario or its vehicle edited after run: resume, collect and
#             shard exit 3 naming it; a FIFO in place of todo or a status is
#             refused at once (no hang)
#  slurm-args --partition, --time with a newline and --cpus-per-task junk:
#             exit 2 before anything is written or submitted; a DIR with a
#             newline: exit 4, sbatch never called; a campaign id with a
#             newline never breaks a line of campaign.sbatch
# The runs of most cases are a stub runner (a program given the arguments
# of `hugbench test`) that writes a file into its --out and ends.
set -u
hb=$1 src=$2 w=$3 what=$4
rm -rf "$w" && mkdir -p "$w" || exit 1
w=$(cd "$w" && pwd -P)
st=0
fail() { echo "campaign_guard $what: FAIL: $*"; st=1; }
scn="$src/tests/set/short.yaml"
# the stub runner: "test FILE --seed N --set ... --out DIR ...": DIR/ran
cat >"$w/stub.sh" <<'SH'
#!/bin/sh
while [ $# -gt 0 ]; do
  [ "$1" = --out ] && { printf '%s\n' "$*" >"$2/ran"; exit 0; }
  shift
done
exit 99
SH
chmod +x "$w/stub.sh"
# camp FILE ID VALUES...: a grid of initial.depth over the short glide
camp() {
  f=$1 id=$2
  shift 2
  { printf 'format: 1\nid: "%s"\nseed: 1\nscenarios: [%s]\nparameters:\n  - key: initial.depth\n    values: [' "$id" "${SCN:-$scn}"
    sep=""
    for v; do printf '%s"%s"' "$sep" "$v"; sep=", "; done
    printf ']\n'; } >"$f"
}
ctl() { printf '%s' "$1" | tr -d '\t\n -~' | od -An -c | tr -d ' \n'; } # control bytes of a text, as od shows them

case $what in
escape)
  # an OSC title, a clear screen and a bell in a grid value, a C1 CSI:
  # refused by the loader (exit 3), never printed raw
  for v in 'a\\e]0;PWNED\\a\\e[2J' 'b\\u009b2J'; do
    printf "format: 1\\nid: esc\\nseed: 1\\nscenarios: [%s]\\nparameters:\\n  - key: title\\n    values: [\"$v\", \"plain\"]\\n" "$scn" >"$w/esc.yaml"
    rc=0
    "$hb" campaign list "$w/esc.yaml" >"$w/list.out" 2>&1 || rc=$?
    [ "$rc" -eq 3 ] || fail "list of $v: exit $rc, not 3: $(cat "$w/list.out")"
    grep -q "field 'parameters\\[0\\].values\\[0\\]'" "$w/list.out" || fail "list of $v: the value not named"
    [ -z "$(ctl "$(cat "$w/list.out")")" ] || fail "list printed control bytes: $(ctl "$(cat "$w/list.out")")"
  done
  # an id with a clear screen: refused by the loader (exit 3) or run; never printed raw
  printf 'format: 1\nid: "x\\e[2Jy"\nseed: 1\nscenarios: [%s]\nparameters:\n  - key: title\n    values: ["a\\e]0;PWNED\\a"]\n' "$scn" >"$w/id.yaml"
  "$hb" campaign run "$w/id.yaml" --out "$w/c" --runner "$w/stub.sh" >"$w/run.out" 2>&1
  rc=$?
  [ "$rc" -eq 1 ] || [ "$rc" -eq 3 ] || fail "run: exit $rc, not 1 (stub runs) or 3 (id refused)"
  [ -z "$(ctl "$(cat "$w/run.out")")" ] || fail "run printed control bytes: $(ctl "$(cat "$w/run.out")")"
  "$hb" campaign list "$w/id.yaml" >"$w/list2.out" 2>&1
  [ -z "$(ctl "$(cat "$w/list2.out")")" ] || fail "list of the id printed control bytes: $(ctl "$(cat "$w/list2.out")")"
  ;;
deep)
  # a working directory of exactly 1103 bytes (the cut DIR/runs/ID was it)
  d=$w
  while [ $((${#d} + 201)) -le 1103 ]; do d=$d/$(printf '%0200d' 0); done
  d=$d/$(printf '%0*d' $((1103 - ${#d} - 1)) 0)
  mkdir -p "$d" && cd "$d" || exit 1
  [ "${#d}" -eq 1103 ] && [ "$(pwd -P)" = "$d" ] || { echo "campaign_guard deep: cannot make the folder"; exit 1; }
  camp c.yaml deep 0.5 0.6
  echo mine >precious
  "$hb" campaign run c.yaml --out c --runner "$w/stub.sh" --quiet >"$w/run.out" 2>&1
  rc=$?
  [ -f "$d/precious" ] && [ -f "$d/c.yaml" ] || fail "the working directory lost its files (exit $rc)"
  [ "$rc" -eq 1 ] || fail "exit $rc, not 1 (the stub's runs have no record): $(cat "$w/run.out")"
  for id in set-short-0000 set-short-0001; do
    [ -f "$d/c/runs/$id/ran" ] || fail "run $id has no folder of its own"
  done
  # a folder in a run's place that the runner did not make is left alone
  cd "$w" || exit 1
  camp c.yaml mark 0.5 0.6
  "$hb" campaign run c.yaml --out c --runner "$w/stub.sh" --quiet >/dev/null 2>&1
  rm -rf c/runs/set-short-0000 && mkdir c/runs/set-short-0000 && echo mine >c/runs/set-short-0000/precious
  "$hb" campaign resume c --quiet >"$w/resume.out" 2>&1
  rc=$?
  [ -f c/runs/set-short-0000/precious ] || fail "resume removed a folder it did not make"
  [ "$rc" -eq 4 ] || fail "resume over a foreign folder: exit $rc, not 4"
  grep -q "set-short-0000: in the way" "$w/resume.out" || fail "no message naming the folder: $(cat "$w/resume.out")"
  ;;
lock)
  cd "$w" || exit 1
  mkfifo ready.fifo gate.fifo || exit 1
  # the first campaign's run says it started, then waits for the gate
  cat >block.sh <<SH
#!/bin/sh
echo started >"$w/ready.fifo"
timeout 120 sh -c 'read x <"\$0"' "$w/gate.fifo"
exec "$w/stub.sh" "\$@"
SH
  chmod +x block.sh
  camp a.yaml first 0.5
  camp b.yaml second 0.6 0.7
  "$hb" campaign run a.yaml --out c --runner "$w/block.sh" --quiet >first.out 2>&1 &
  first=$!
  read -r x <ready.fifo # the first campaign runs (and holds c's lock)
  cp c/campaign.plan plan.before
  "$hb" campaign run b.yaml --out c --runner "$w/stub.sh" >second.out 2>&1
  rc=$?
  [ "$rc" -eq 4 ] || fail "second run: exit $rc, not 4"
  grep -q "in use by another hugbench" second.out || fail "second run: $(cat second.out)"
  cmp -s plan.before c/campaign.plan || fail "the refused run rewrote campaign.plan"
  "$hb" campaign resume c --runner "$w/stub.sh" >resume.out 2>&1
  rc=$?
  [ "$rc" -eq 4 ] || fail "resume --runner: exit $rc, not 4"
  cmp -s plan.before c/campaign.plan || fail "the refused resume --runner rewrote campaign.plan"
  echo go >gate.fifo
  wait "$first"
  rc=$?
  [ "$rc" -eq 1 ] || fail "the first campaign: exit $rc, not 1 (the stub's run has no record): $(cat first.out)"
  cmp -s plan.before c/campaign.plan || fail "campaign.plan changed"
  ;;
shard)
  cd "$w" || exit 1
  camp c.yaml shard 0.5 0.6
  "$hb" campaign run c.yaml --out c --runner "$w/stub.sh" --quiet >/dev/null 2>&1
  for kn in 4294967296/4294967296 1/4294967297 18446744073709551617/1 0/1 2/1 1/0 +1/2 " 1/2" 1/2x 1/100001 1/ /2 1//2; do
    "$hb" campaign shard c "$kn" --quiet >out 2>&1
    rc=$?
    [ "$rc" -eq 2 ] || fail "shard '$kn': exit $rc, not 2"
    grep -q "is not K/N" out || fail "shard '$kn': $(cat out)"
  done
  "$hb" campaign shard c 2/2 --quiet >out 2>&1 || fail "shard 2/2: exit $? ($(cat out))"
  ;;
inputs)
  cd "$w" || exit 1
  cp "$src/fixtures/vehicles/hug200.yaml" v.yaml
  sed "s|^vehicle:.*|vehicle: v.yaml|; s|value: 60, unit: s|value: 5, unit: s|; s|at: {value: 30, unit: s}|at: {value: 2, unit: s}|" "$scn" >s.yaml
  SCN=s.yaml camp c.yaml inputs 0.5 0.6
  "$hb" campaign run c.yaml --out c -j 2 --quiet >run.out 2>&1 || fail "run: exit $? ($(cat run.out))"
  grep -q '^input scenario fnv1a64:[0-9a-f]* s.yaml$' c/campaign.plan || fail "the plan has no scenario hash: $(cat c/campaign.plan)"
  grep -q '^input vehicle fnv1a64:[0-9a-f]* ./v.yaml$\|^input vehicle fnv1a64:[0-9a-f]* v.yaml$' c/campaign.plan || fail "the plan has no vehicle hash: $(cat c/campaign.plan)"
  grep -q '^version hugbench ' c/campaign.plan || fail "the plan has no version"
  rm c/runs/set-short-0001/status
  cp s.yaml s.orig
  sed -i 's|value: 5, unit: s|value: 7, unit: s|' s.yaml
  for sub in resume collect "shard c 1/1"; do
    set -- $sub
    [ $# -eq 1 ] && set -- "$1" c
    "$hb" campaign "$@" --quiet >out 2>&1
    rc=$?
    [ "$rc" -eq 3 ] || fail "$1 after the scenario changed: exit $rc, not 3"
    grep -q "scenario s.yaml" out || fail "$1: the message does not name the scenario: $(cat out)"
  done
  [ ! -e c/runs/set-short-0001/status ] || fail "resume ran a run of the changed scenario"
  cp s.orig s.yaml
  echo "# edited" >>v.yaml
  "$hb" campaign resume c --quiet >out 2>&1
  rc=$?
  [ "$rc" -eq 3 ] || fail "resume after the vehicle changed: exit $rc, not 3"
  grep -q "vehicle .*v.yaml" out || fail "resume: the message does not name the vehicle: $(cat out)"
  cp "$src/fixtures/vehicles/hug200.yaml" v.yaml
  "$hb" campaign resume c --quiet >out 2>&1 || fail "resume with the inputs as planned: exit $? ($(cat out))"
  # the plan carries any path: a working directory with a newline and a
  # backslash, a scenario whose name starts with a blank
  odd="$w/new
line\\x"
  mkdir -p "$odd" && cp s.yaml "$odd/ s.yaml" && cp v.yaml "$odd/v.yaml" || exit 1
  (cd "$odd" && SCN="' s.yaml'" camp c.yaml odd 0.5 && "$hb" campaign run c.yaml --out c --runner "$w/stub.sh" --quiet) >out 2>&1
  rc=$?
  [ "$rc" -eq 1 ] || fail "run from a folder with a newline: exit $rc, not 1 (the stub's run has no record): $(cat out)"
  "$hb" campaign collect "$odd/c" --quiet >out 2>&1
  rc=$?
  [ "$rc" -eq 1 ] || fail "collect of a plan with a newline in its paths: exit $rc, not 1: $(cat out)"
  # readers: a FIFO is refused at once
  mv c/todo todo.keep && mkfifo c/todo
  timeout 20 "$hb" campaign shard c 1/1 --quiet >out 2>&1
  rc=$?
  [ "$rc" -eq 3 ] || fail "shard with a FIFO todo: exit $rc, not 3 (124: it hung)"
  rm c/todo && mv todo.keep c/todo
  mv c/runs/set-short-0000/status status.keep && mkfifo c/runs/set-short-0000/status
  timeout 20 "$hb" campaign collect c --quiet >out 2>&1
  rc=$?
  [ "$rc" -eq 1 ] || fail "collect with a FIFO status: exit $rc, not 1 (124: it hung)"
  ;;
slurm-args)
  cd "$w" || exit 1
  # a fake sbatch: records the script it was given and says job 42; squeue: none left
  mkdir bin
  printf '#!/bin/sh\nfor a; do s=$a; done\ncp "$s" "%s/submitted.sbatch"\necho 42\n' "$w" >bin/sbatch
  printf '#!/bin/sh\nexit 0\n' >bin/squeue
  chmod +x bin/sbatch bin/squeue
  camp c.yaml args 0.5
  nl='
'
  for opt in "--partition=hug${nl}touch INJECTED" "--partition=a b" "--partition=" "--time=1:00${nl}#SBATCH --x" \
             "--time=1:2:3:4" "--time=soon" "--cpus-per-task=2${nl}x" "--cpus-per-task=0"; do
    PATH="$w/bin:$PATH" "$hb" campaign run c.yaml --out c1 --slurm "$opt" --no-wait >out 2>&1
    rc=$?
    [ "$rc" -eq 2 ] || fail "$(printf '%s' "$opt" | tr '\n' '|'): exit $rc, not 2"
    [ ! -e c1 ] && [ ! -e submitted.sbatch ] || fail "$(printf '%s' "$opt" | tr '\n' '|'): something was written or submitted"
    rm -rf c1 submitted.sbatch
  done
  PATH="$w/bin:$PATH" "$hb" campaign run c.yaml --out c2 --slurm --partition=hug,debug --time=1-02:03 --cpus-per-task=2 --no-wait >out 2>&1 ||
    fail "good options: exit $? ($(cat out))"
  grep -qx '#SBATCH --partition="hug,debug"' submitted.sbatch && grep -qx '#SBATCH --time="1-02:03"' submitted.sbatch ||
    fail "the options are not in the script: $(cat submitted.sbatch)"
  rm -f submitted.sbatch
  # DIR with a newline: refused before anything is submitted
  PATH="$w/bin:$PATH" "$hb" campaign run c.yaml --out "$w/new${nl}line" --slurm --no-wait >out 2>&1
  rc=$?
  [ "$rc" -eq 4 ] || fail "DIR with a newline: exit $rc, not 4"
  grep -q "cannot go into an #SBATCH line" out || fail "DIR with a newline: $(cat out)"
  [ ! -e submitted.sbatch ] || fail "DIR with a newline: submitted"
  [ ! -e "$w/new${nl}line" ] || fail "DIR with a newline: made (and written)"
  # run from a working directory with a newline (the script's --chdir)
  mkdir "$w/cwd${nl}nl" || exit 1
  (cd "$w/cwd${nl}nl" && PATH="$w/bin:$PATH" "$hb" campaign run "$w/c.yaml" --out c --slurm --no-wait) >out 2>&1
  rc=$?
  [ "$rc" -eq 4 ] && grep -q "the working directory .*cannot go into an #SBATCH line" out ||
    fail "a working directory with a newline: exit $rc: $(cat out)"
  [ ! -e submitted.sbatch ] && [ ! -e "$w/cwd${nl}nl/c" ] || fail "a working directory with a newline: written or submitted"
  # a campaign id with a newline: refused by the loader, or kept off any line of its own
  camp i.yaml 'x\ntouch INJECTED #' 0.5
  PATH="$w/bin:$PATH" "$hb" campaign run i.yaml --out c3 --slurm --no-wait >out 2>&1
  rc=$?
  if [ "$rc" -ne 3 ]; then
    [ "$rc" -eq 0 ] || fail "id with a newline: exit $rc, not 0 or 3: $(cat out)"
    bad=$(grep -v -e '^#' -e '^exec ' submitted.sbatch)
    [ -z "$bad" ] || fail "campaign.sbatch has a line of the id's: $bad"
    [ "$(grep -c '^exec ' submitted.sbatch)" -eq 1 ] || fail "campaign.sbatch: $(cat submitted.sbatch)"
  fi
  ;;
*) echo "guards.sh: unknown case $what"; exit 2 ;;
esac
[ "$st" -eq 0 ] && echo "campaign_guard $what: passed"
exit "$st"

#!/bin/sh
# interrupt.sh HUGBENCH SOURCE_DIR WORK SIG
# `campaign run -j 2` interrupted by SIGINT or SIGTERM (to the runner alone,
# as a CI timeout sends it) while one of its runs hangs (the test's runner
# holds the run at 0.7 m of tests/campaign/interrupt.yaml until it is
# killed): the campaign ends with 128 + N and says so; the hung run is
# recorded as killed by the SIGTERM it was forwarded; every run that ended
# keeps its status, none is half there (a run folder without a status);
# `resume` runs again exactly the runs that are missing or broke, and the
# campaign.json and junit.xml it merges are the same bytes as those of the
# same campaign run without a stop.
set -u
hb=$1 src=$2 w=$3 sig=$4
fail() { echo "interrupt: SIG$sig: $*"; exit 1; }
rm -rf "$w" && mkdir -p "$w" || exit 1
cd "$src" || exit 1
camp=tests/campaign/interrupt.yaml
want=$([ "$sig" = INT ] && echo 130 || echo 143)
# the runner: hugbench, but the run at 0.7 m hangs while $w/hold exists
# (the first one to take it says so in $w/held)
cat >"$w/runner.sh" <<EOS
#!/bin/sh
case " \$* " in *"initial.depth=0.7 m"*)
  if rm "$w/hold" 2>/dev/null; then : >"$w/held"; exec sleep 600; fi ;;
esac
exec "$hb" "\$@"
EOS
chmod +x "$w/runner.sh"
"$hb" campaign run "$camp" --out "$w/ref" -j 1 --quiet --runner "$w/runner.sh" >"$w/ref.out" 2>&1 ||
  fail "the campaign without a stop: exit $? ($(tail -3 "$w/ref.out"))"
: >"$w/hold"
"$hb" campaign run "$camp" --out "$w/c" -j 2 --runner "$w/runner.sh" >"$w/c.out" 2>"$w/c.err" &
pid=$!
end=$(($(date +%s) + 60))
until [ -f "$w/held" ]; do
  kill -0 "$pid" 2>/dev/null || fail "the campaign ended before its run at 0.7 m started: $(cat "$w/c.err")"
  [ "$(date +%s)" -lt "$end" ] || { kill -KILL "$pid"; fail "the run at 0.7 m did not start within 60 s"; }
  sleep 0.05
done
kill -"$sig" "$pid"
wait "$pid"
rc=$?
[ "$rc" -eq "$want" ] || fail "exit $rc, not $want: $(cat "$w/c.err")"
grep -q "^hugbench campaign: interrupted by signal $((want - 128))\$" "$w/c.err" ||
  fail "it does not say interrupted: $(tail -3 "$w/c.err")"
id=$("$hb" campaign list "$camp" | grep 'initial.depth=0.7 m' | cut -f1)
hung=$w/c/runs/$id
[ -n "$id" ] && [ -d "$hung" ] || fail "no folder of the hung run ($id)"
[ "$(head -1 "$hung/status" 2>/dev/null)" = "signal 15" ] || fail "the hung run's status is not 'signal 15': $(cat "$hung/status" 2>&1)"
for d in "$w"/c/runs/*/; do
  [ -f "$d/status" ] || fail "$d: a run folder without a status"
done
# resume: the runs that ended with a complete record are kept as they are
# (their status untouched), every other one runs again
mkdir "$w/before" && for d in "$w"/c/runs/*/; do cp "$d/status" "$w/before/$(basename "$d")"; done
"$hb" campaign resume "$w/c" -j 2 >"$w/r.out" 2>"$w/r.err" || fail "resume: exit $? ($(tail -3 "$w/r.err"))"
kept=0
for f in "$w"/before/*; do cmp -s "$f" "$w/c/runs/$(basename "$f")/status" && kept=$((kept + 1)); done
again=$((8 - kept))
[ "$kept" -lt 8 ] || fail "nothing ran again"
grep -q "resume: $again of 8 run(s) to run again" "$w/r.err" || fail "resume ran other runs than the $again not kept: $(head -1 "$w/r.err")"
cmp "$w/ref/campaign.json" "$w/c/campaign.json" || fail "the resumed campaign.json differs from the one without a stop"
cmp "$w/ref/junit.xml" "$w/c/junit.xml" || fail "the resumed junit.xml differs from the one without a stop"
echo "interrupt: SIG$sig: exit $want, the hung run killed, $kept run(s) kept, $again run again by resume: campaign.json and junit.xml as without a stop"

#!/bin/sh
# baseline.sh HUGBENCH SOURCE_DIR WORK: a campaign compared with a stored run
# (campaign run --baseline DIR): a grid of the axial drag at its own value
# and 10 % above; the first run equals the stored run of its scenario and
# passes, the second differs and fails, its check 'baseline' failed in
# campaign.json and named in junit.xml; a scenario without a stored run is
# refused before anything runs (exit 3); resume keeps the baseline.
hb=$1 src=$2 w=$3
fail() { echo "campaign_baseline: $*"; exit 1; }
rm -rf "$w" && mkdir -p "$w" || exit 1
cd "$w" || exit 1
scn=$src/tests/compare/dive.yaml
"$hb" test --quiet --no-dds --out run "$scn" >/dev/null || fail "the baseline's run: exit $?"
"$hb" compare --store bl/compare-dive run/compare-dive >/dev/null || fail "compare --store: exit $?"
cat >camp.yaml <<CAMP
format: 1
id: baseline-grid
seed: 5
samples: 1
scenarios: [$scn]
parameters:
  - {key: vehicle.hull_hydrodynamics.cd_axial, values: ["*1", "*1.1"]}
CAMP
"$hb" campaign run camp.yaml --out c --baseline bl -j 2 --quiet >out.txt 2>&1
rc=$?
[ $rc -eq 1 ] || fail "exit $rc, expected 1 (one run differs): $(cat out.txt)"
/usr/bin/python3 - c/campaign.json "$w/bl" <<'PY' || exit 1
import json, sys
j = json.load(open(sys.argv[1]))
assert j["campaign"]["baseline"] == sys.argv[2], j["campaign"]["baseline"]
runs = {r["id"]: r for r in j["runs"]}
def base(r):
    return [c["verdict"] for c in r["checks"] if c["id"] == "baseline"]
a, b = runs["compare-dive-0000"], runs["compare-dive-0001"]
assert a["verdict"] == "pass" and base(a) == ["pass"], a
assert b["verdict"] == "fail" and base(b) == ["fail"], b
assert all(c["verdict"] == "pass" for c in b["checks"] if c["id"] != "baseline"), b
rate = j["pass_rates"]["checks"]["compare-dive/baseline"]
assert rate["pass"] == 1 and rate["fail"] == 1, rate
print("campaign_baseline: the run at its own drag equals the stored run; +10 % drag differs and fails")
PY
grep -q 'baseline: .*dive_horizontal_speed' c/junit.xml || fail "junit.xml does not name the metrics out of tolerance"
grep -q "^baseline $w/bl\$" c/campaign.plan || fail "the plan does not keep the baseline"
# resume (nothing broke: it collects again) keeps the baseline
"$hb" campaign resume c --quiet >/dev/null 2>&1
[ $? -eq 1 ] || fail "resume: not exit 1"
grep -q "\"baseline\": \"$w/bl\"" c/campaign.json || fail "resume lost the baseline"
# no stored run for the scenario: refused, nothing run
mkdir -p empty
"$hb" campaign run camp.yaml --out c2 --baseline empty >out2.txt 2>&1
rc=$?
[ $rc -eq 3 ] || fail "a baseline without the scenario: exit $rc, expected 3"
grep -q "no stored run of scenario compare-dive" out2.txt || fail "the message does not say: $(cat out2.txt)"
[ ! -d c2/runs ] || fail "runs were started"
echo "campaign_baseline: a campaign against its baseline, a missing baseline refused"

#!/bin/sh
# campaign_local.sh HUGBENCH SOURCE_DIR WORK
# A campaign of 48 short lockstep runs with dispersions (tests/campaign/
# local.yaml), run with -j 2 and with -j 1: the two campaign.json are the
# same bytes, junit.xml validates, and every run re-run with its reproduce
# command (from `campaign list`, the command campaign.json records) writes
# the same telemetry.csv, byte for byte.
set -u
hb=$1 src=$2 w=$3
rm -rf "$w" && mkdir -p "$w" || exit 1
cd "$src" || exit 1
camp=tests/campaign/local.yaml
st=0
fail() { echo "campaign_local: $*"; st=1; }
"$hb" campaign run "$camp" --out "$w/j2" -j 2 >"$w/j2.out" 2>"$w/j2.err" || fail "-j 2: exit $? ($(tail -3 "$w/j2.err"))"
"$hb" campaign run "$camp" --out "$w/j1" -j 1 --quiet >"$w/j1.out" 2>&1 || fail "-j 1: exit $?"
cmp "$w/j1/campaign.json" "$w/j2/campaign.json" || fail "campaign.json differs between -j 1 and -j 2"
n=$(grep -c '"verdict": "pass"' "$w/j1/campaign.json")
[ "$n" -ge 48 ] || fail "$n runs passed, not 48"
grep -q '^\[48/48\] .*ETA' "$w/j2.err" || fail "no progress line with an ETA on stderr"
xmllint --noout --schema "$src/tests/reports/junit.xsd" "$w/j1/junit.xml" 2>"$w/xmllint.err" ||
  fail "junit.xml does not validate: $(cat "$w/xmllint.err")"
[ "$(grep -c '<testcase ' "$w/j1/junit.xml")" -eq 48 ] || fail "junit.xml has not one testcase per run"
# the campaign's report: well-formed, a histogram per metric, a scatter per
# metric and dispersed parameter (three here), no failing run
r=$w/j1/report.html
xmllint --noout "$r" 2>"$w/xmllint.err" || fail "report.html is not well-formed: $(head -3 "$w/xmllint.err")"
h=$(grep -c ' of 48 runs</title>' "$r")
none=$(grep -c ': no run has it.</p>' "$r") # time to surface: these short runs never surface
[ $((h + none)) -eq 6 ] && [ "$h" -ge 4 ] || fail "report.html: $h histograms and $none without data, not one per metric"
sc=$(grep -c ' against [^<]*</title>' "$r")
[ "$sc" -eq $((h * 3)) ] || fail "report.html: $sc scatters, not $h metrics x 3 dispersed parameters"
grep -q 'None: every run passed.' "$r" || fail "report.html: failing runs listed in a campaign that passed"
# the list's commands are campaign.json's
"$hb" campaign list "$camp" >"$w/list" || fail "campaign list: exit $?"
# every run, again, by its reproduce command
k=0
while IFS="$(printf '\t')" read -r id seed cmd; do
  grep -qF "\"command\": \"$(printf '%s' "$cmd" | sed 's/\\/\\\\/g')\"" "$w/j1/campaign.json" ||
    fail "$id: campaign.json does not record the command: $cmd"
  eval "set -- ${cmd#hugbench }"
  "$hb" "$@" --out "$w/re/$id" --quiet --no-dds >"$w/re.out" 2>&1 || fail "$id: reproduce exit $?"
  scn=$(ls "$w/j1/runs/$id" | grep -v -e '\.' -e status)
  # the run's own record names the same command (its summary's reproduce line)
  grep -qF "reproduce          $cmd" "$w/j1/runs/$id/$scn/summary.txt" ||
    fail "$id: summary.txt's reproduce line is not the campaign's command"
  cmp -s "$w/re/$id/$scn/telemetry.csv" "$w/j1/runs/$id/$scn/telemetry.csv" ||
    fail "$id: the reproduce command's telemetry.csv differs"
  k=$((k + 1))
done <"$w/list"
[ "$k" -eq 48 ] || fail "$k runs listed, not 48"
# the runs do differ: the dispersion reached them
[ "$(cat "$w"/j1/runs/*/*/telemetry.csv | md5sum)" != "$(cat "$w"/j1/runs/set-short-0000/*/telemetry.csv | md5sum)" ] || fail "every run is the same"
n_drag=$(grep -o '"set": "\*[0-9.]*"' "$w/j1/campaign.json" | sort -u | wc -l)
[ "$n_drag" -eq 48 ] || fail "$n_drag distinct drag factors, not 48"
[ "$st" -eq 0 ] && echo "campaign_local: 48 runs, -j 1 and -j 2 give the same campaign.json, junit.xml validates, each reproduce command gives the same telemetry.csv"
exit "$st"

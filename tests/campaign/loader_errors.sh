#!/bin/sh
# loader_errors.sh HUGBENCH SOURCE_DIR WORK
# A bad campaign file stops everything before anything runs: exit 3, the
# message at FILE:LINE:COL of the culprit, no output folder.  Each case is a
# campaign file and the start of the message expected.
set -u
hb=$1 src=$2 w=$3
rm -rf "$w" && mkdir -p "$w" || exit 1
scn="$src/tests/set/short.yaml"
st=0
n=0
# case NAME 'EXPECTED MESSAGE (after FILE:)' LINES...
# (NAME starting with "noscn-": no scenarios line of its own)
case_() {
  name=$1 want=$2
  shift 2
  f="$w/$name.yaml"
  sl="scenarios: [$scn]"
  case $name in noscn-*) sl="# (no scenarios line)" ;; esac
  { printf 'format: 1\nid: %s\nseed: 1\n%s\n' "$name" "$sl"; printf '%s\n' "$@"; } >"$f"
  out=$("$hb" campaign run "$f" --out "$w/out-$name" 2>&1)
  rc=$?
  n=$((n + 1))
  if [ "$rc" -ne 3 ]; then echo "$name: exit $rc, not 3: $out"; st=1; fi
  case $out in
    *"$f:$want"*) ;;
    *) echo "$name: expected '$f:$want' in: $out"; st=1 ;;
  esac
  case $out in *"nothing was run"*) ;; *) echo "$name: no 'nothing was run': $out"; st=1 ;; esac
  if [ -e "$w/out-$name" ]; then echo "$name: $w/out-$name was created"; st=1; fi
}
case_ unknown-key "6:11: field 'parameters[0].key': $scn: unknown key 'densty' in 'environment' (did you mean 'density'?)" \
  "parameters:" "  - {key: environment.densty, values: [998]}"
case_ unknown-vehicle-key "7:11: field 'parameters[1].key': $scn: unknown key 'cd_axal' in 'hull_hydrodynamics' (did you mean 'cd_axial'?)" \
  "parameters:" "  - {key: initial.depth, values: [1]}" "  - {key: vehicle.hull_hydrodynamics.cd_axal, dist: uniform, lo: '*0.9', hi: '*1.1'}"
case_ outside-range-hi "9:9: field 'parameters[0].hi': the bounds, 950 .. 1200 kg/m^3 lie outside the range of 'environment.density' (900 .. 1100 kg/m^3)" \
  "parameters:" "  - key: environment.density" "    dist: uniform" "    lo: 950" "    hi: 1200"
case_ outside-range-factor "8:9: field 'parameters[0].lo': the bounds," \
  "parameters:" "  - key: vehicle.hull_hydrodynamics.cd_axial" "    dist: uniform" "    lo: '*-0.5'" "    hi: '*1.2'"
case_ normal-unbounded "8:11: field 'parameters[0].mean': mean +- 4 sd, 840 .. 1160 kg/m^3 lie outside" \
  "parameters:" "  - key: environment.density" "    dist: normal" "    mean: 1000" "    sd: 40"
case_ noscn-empty-scenarios "5:12: field 'scenarios': no scenario: an empty campaign" "scenarios: []"
case_ zero-samples "5:10: field 'samples': 0 samples: the campaign has zero runs" "samples: 0"
case_ empty-grid "7:13: field 'parameters[0].values': an empty grid" \
  "parameters:" "  - key: initial.depth" "    values: []"
case_ no-tag "4:12: field 'scenarios': no scenario has one of the campaign's tags: an empty campaign" "tags: [nosuch]"
case_ bad-dist "7:11: field 'parameters[0].dist': 'gauss' is not a distribution (uniform, normal or truncnormal)" \
  "parameters:" "  - key: initial.depth" "    dist: gauss" "    mean: 1"
case_ no-sd "6:5: field 'parameters[0].sd': required by dist normal" \
  "parameters:" "  - key: initial.depth" "    dist: normal" "    mean: 1 m"
case_ bad-bound "8:9: field 'parameters[0].lo': 'abc' is not a number" \
  "parameters:" "  - key: initial.depth" "    dist: uniform" "    lo: abc" "    hi: 2"
case_ lo-above-hi "9:9: field 'parameters[0].hi': hi must be above lo" \
  "parameters:" "  - key: initial.depth" "    dist: uniform" "    lo: 2" "    hi: 1"
case_ unknown-field "10:5: field 'parameters[0].median': unknown key 'median'" \
  "parameters:" "  - key: initial.depth" "    dist: uniform" "    lo: 1" "    hi: 2" "    median: 3"
case_ grid-and-dist "6:5: field 'parameters[0]': 'values' (a grid) and 'dist' (a dispersion): give one" \
  "parameters:" "  - {key: initial.depth, values: [1], dist: uniform, lo: 1, hi: 2}"
case_ refused-value "6:5: field 'parameters[0]': run set-short-0001: --set environment.density=1200: $scn:9:20: field 'environment.density.value': density 1200 kg/m^3 is not water (900 .. 1100)" \
  "parameters:" "  - {key: environment.density, values: [998, 1200]}"
[ "$st" -eq 0 ] && echo "loader_errors: $n bad campaign files, each refused with its FILE:LINE:COL and exit 3, nothing run"
exit "$st"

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
# The file starts with format, id (NAME), seed (1) and scenarios lines, each
# left out when LINES give their own (the first LINES then come first).
case_() {
  name=$1 want=$2
  shift 2
  f="$w/$name.yaml"
  il="id: $name" sdl="seed: 1" sl="scenarios: [$scn]"
  for l in "$@"; do
    case $l in
      id:*) il="# (its own id)" ;;
      seed:*) sdl="# (its own seed)" ;;
      scenarios:*) sl="# (its own scenarios)" ;;
    esac
  done
  { printf 'format: 1\n%s\n%s\n%s\n' "$il" "$sdl" "$sl"; printf '%s\n' "$@"; } >"$f"
  out=$(timeout -k 5 120 "$hb" campaign run "$f" --out "$w/out-$name" 2>&1)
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
case_ empty-scenarios "5:12: field 'scenarios': no scenario: an empty campaign" "scenarios: []"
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
# libcyaml's unknown key and missing field, worded as every loader words them
case_ unknown-field "10:5: field 'parameters[0].median': unknown key 'median' in 'parameters[0]'; allowed keys: key, values, dist, mean, sd, lo, hi" \
  "parameters:" "  - key: initial.depth" "    dist: uniform" "    lo: 1" "    hi: 2" "    median: 3"
case_ unknown-top-field "5:1: field 'priority': unknown key 'priority' in the top level; allowed keys: format, id, seed, samples, scenarios, tags, parameters" \
  "priority: 1"
case_ missing-field "6:5: field 'parameters[0].key': required field is missing from 'parameters[0]'" \
  "parameters:" "  - values: [1]"
case_ grid-and-dist "6:5: field 'parameters[0]': 'values' (a grid) and 'dist' (a dispersion): give one" \
  "parameters:" "  - {key: initial.depth, values: [1], dist: uniform, lo: 1, hi: 2}"
case_ refused-value "6:46: field 'parameters[0].values[1]': --set environment.density=1200: $scn:9:20: field 'environment.density.value': density 1200 kg/m^3 is not water (900 .. 1100)" \
  "parameters:" "  - {key: environment.density, values: [998, 1200]}"

# Counts in checked arithmetic (issue 23, item 2): 11 grids of 64 values
# (64^11 wraps to 0 in 64 bits), 64^5 x 8 points x 2^31 samples (2^64).
g64=$(awk 'BEGIN { for (i = 0; i < 64; i++) printf "%s%d", i ? ", " : "", 950 + i }')
case_ grids-wrap "6:3: field 'parameters': the grids up to parameters[2] have 262144 points: at most 100000 runs" \
  "parameters:" \
  "  - {key: environment.density, values: [$g64]}" "  - {key: environment.seabed, values: [$g64]}" \
  "  - {key: initial.depth, values: [$g64]}" "  - {key: duration, values: [$g64]}" \
  "  - {key: 'timeline[0].at', values: [$g64]}" "  - {key: 'timeline[0].params.bias_deg_s', values: [$g64]}" \
  "  - {key: 'checks[0].band[1]', values: [$g64]}" "  - {key: 'checks[1].band[1]', values: [$g64]}" \
  "  - {key: 'environment.current[0].north', values: [$g64]}" \
  "  - {key: 'environment.current[0].east', values: [$g64]}" \
  "  - {key: 'environment.current[0].depth', values: [$g64]}"
case_ samples-wrap "5:10: field 'samples': 2147483648: out of 1 .. 100000" "samples: 2147483648" \
  "parameters:" \
  "  - {key: environment.density, values: [$g64]}" "  - {key: environment.seabed, values: [$g64]}" \
  "  - {key: initial.depth, values: [$g64]}" "  - {key: duration, values: [$g64]}" \
  "  - {key: 'timeline[0].at', values: [$g64]}" "  - {key: 'checks[0].band[1]', values: [1, 2, 3, 4, 5, 6, 7, 8]}"
case_ runs-over "5:10: field 'samples': 1 scenarios x 2 grid points x 50001 samples: more than 100000 runs" \
  "samples: 50001" "parameters:" "  - {key: environment.density, values: [998, 999]}"
case_ samples-huge "5:10: field 'samples': 99999999999999999999999: out of 1 .. 100000" "samples: 99999999999999999999999"
# seed and samples: decimal digits only (item 19)
case_ samples-hex "5:10: field 'samples': '0x10' is not a decimal integer (digits only: 1 .. 100000)" "samples: 0x10"
case_ seed-negative "5:7: field 'seed': '-1' is not a decimal integer (digits only: 0 .. 18446744073709551615)" "seed: -1"
case_ seed-over "5:7: field 'seed': 18446744073709551616: out of 0 .. 18446744073709551615" "seed: 18446744073709551616"
# the campaign's id is an identifier (items 1 and 7)
rule="an id is letters, digits, '_', '.' and '-', not starting with '.' or '-'"
case_ id-newline "5:5: field 'id': the id has a newline at byte 2: $rule" 'id: "x\ntouch INJECTED #"'
case_ id-dotdot "5:5: field 'id': '..' is not an id: $rule" "id: .."
case_ id-dot "5:5: field 'id': '.' is not an id: $rule" "id: ."
case_ id-dash "5:5: field 'id': '-x' is not an id: $rule" "id: '-x'"
case_ id-empty "5:5: field 'id': an empty id: $rule" 'id: ""'
case_ id-slash "5:5: field 'id': the id has '/' at byte 2: $rule" "id: a/b"
case_ id-escape "5:5: field 'id': the id has a control character (0x1B) at byte 2: $rule" 'id: "a\e]0;x\a"'
# every grid value checked at load (items 17, 5): no empty value, no control character
case_ value-empty "6:30: field 'parameters[0].values[1]': an empty value (--set takes KEY=VALUE, both given)" \
  "parameters:" '  - {key: title, values: [a, ""]}'
case_ value-newline "6:27: field 'parameters[0].values[0]': the value has a newline at byte 2: no control characters" \
  "parameters:" '  - {key: title, values: ["a\nb"]}'
case_ value-escape "6:27: field 'parameters[0].values[0]': the value has a control character (0x1B) at byte 1: no control characters" \
  "parameters:" '  - {key: title, values: ["\e[2J"]}'
case_ key-escape "6:11: field 'parameters[0].key': the key has a control character (0x07) at byte 24: no control characters" \
  "parameters:" '  - {key: "timeline[0].params.bias\a", values: [1]}'
# the same field spelled two ways (item 16)
case_ same-field-id "7:11: field 'parameters[1].key': 'checks[0].band[1]' and parameters[0] 'checks[max-depth].band[1]' set the same field ('checks[0].band[1]' and 'checks[0].band[1]' in $scn): give it once" \
  "parameters:" "  - {key: 'checks[max-depth].band[1]', values: [205]}" "  - {key: 'checks[0].band[1]', values: [206]}"
case_ same-field-value "7:11: field 'parameters[1].key': 'environment.density.value' and parameters[0] 'environment.density' set the same field" \
  "parameters:" "  - {key: environment.density, values: [998]}" "  - {key: environment.density.value, dist: uniform, lo: 990, hi: 1000}"
case_ same-field-list "7:11: field 'parameters[1].key': 'checks[heading].band' and parameters[0] 'checks[1].band[0]' set the same field" \
  "parameters:" "  - {key: 'checks[1].band[0]', values: [0]}" "  - {key: 'checks[heading].band', values: ['[0, 359]']}"
case_ same-field-vector "7:11: field 'parameters[1].key': 'vehicle.masses.fixed.position.value[2]' and parameters[0] 'vehicle.masses.fixed.position[2]' set the same field" \
  "parameters:" "  - {key: 'vehicle.masses.fixed.position[2]', values: [0.004]}" \
  "  - {key: 'vehicle.masses.fixed.position.value[2]', values: [0.005]}"
# values fine alone, refused together: each scenario's first run is loaded whole (item 18)
case_ refused-combination "7:5: field 'parameters[1]': run set-short-0000: --set timeline[0].at=50 s: $scn:21:16: field 'timeline[0].at.value': at 50 s is outside the run [0, 40] s" \
  "parameters:" "  - {key: duration, values: [40 s]}" "  - {key: 'timeline[0].at', values: [50 s]}"
# a normal's draw past the key's range, in any run (item 18: every draw checked, none loaded)
case_ draw-outside "7:5: field 'parameters[0]': run set-short-05018 draws environment.density = 894.2974068431954 kg/m^3, outside its range (900 .. 1100 kg/m^3) in $scn; bound it with dist truncnormal" \
  "samples: 50000" "parameters:" "  - {key: environment.density, dist: normal, mean: 1000, sd: 24.99}"
# a folder of more scenario files than the limit (item 14): refused, none dropped
mkdir -p "$w/many" || exit 1
i=0
while [ $i -lt 260 ]; do
  sed "s|^id: .*|id: many-$i|; s|^vehicle: .*|vehicle: $src/fixtures/vehicles/hug200.yaml|" "$scn" >"$w/many/s$i.yaml"
  i=$((i + 1))
done
case_ folder-over "5:13: field 'scenarios[0]': $w/many holds 260 scenario files (*.yaml): at most 256" \
  "scenarios: [$w/many]"
# a scenario path longer than the runs keep whole (511 bytes): refused, never cut
d100=$(printf '%0100d' 0)
deep="$w/$d100/$d100/$d100/$d100/$d100"
mkdir -p "$deep" || exit 1
sed "s|^vehicle: .*|vehicle: $src/fixtures/vehicles/hug200.yaml|" "$scn" >"$deep/short.yaml"
case_ path-long "5:13: field 'scenarios[0]': the path is longer than 511 bytes" "scenarios: [$deep/short.yaml]"
[ "$st" -eq 0 ] && echo "loader_errors: $n bad campaign files, each refused with its FILE:LINE:COL and exit 3, nothing run"
exit "$st"

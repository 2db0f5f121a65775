#!/bin/sh
# --set gives the run of a file with the value written in it, byte for byte:
# the telemetry of `hugbench test short.yaml --seed 9 --set ...` must equal
# that of copies of the scenario and vehicle files edited by hand, and differ
# from the run without the sets (so the sets did something).
set -eu
HB=$1 SRC=$2 W=$3
rm -rf "$W" && mkdir -p "$W"
S=$SRC/tests/set/short.yaml
V=$SRC/fixtures/vehicles/hug200.yaml
"$HB" test --quiet --out "$W/base" "$S" > "$W/base.log"
"$HB" test --quiet --out "$W/set" "$S" --seed 9 --set environment.density=1000 \
  --set 'environment.current[0].north=0.3 kn' --set 'timeline[imu_gyro_bias].at=20 s' \
  --set 'timeline[0].params.bias_deg_s=*2' \
  --set 'vehicle.hull_hydrodynamics.cd_axial=0.1' > "$W/set.log"
# the same values written in the files
sed -E 's|cd_axial: \{value: [0-9.]+,|cd_axial: {value: 0.1,|' "$V" > "$W/vehicle.yaml"
grep -q 'cd_axial: {value: 0.1,' "$W/vehicle.yaml"
sed -e 's|^vehicle: .*|vehicle: '"$W"'/vehicle.yaml|' \
    -e 's|density: {value: 998,|density: {value: 1000,|' \
    -e 's|north: {value: 0.1, unit: m/s}|north: {value: 0.3, unit: kn}|' \
    -e 's|at: {value: 30, unit: s}|at: {value: 20, unit: s}|' \
    -e 's|bias_deg_s: 0.5|bias_deg_s: 1|' \
    -e 's|^seed: 7|seed: 9|' "$S" > "$W/edited.yaml"
"$HB" test --quiet --out "$W/file" "$W/edited.yaml" > "$W/file.log"
cmp "$W/set/set-short/telemetry.csv" "$W/file/set-short/telemetry.csv"
cmp "$W/set/set-short/events.csv" "$W/file/set-short/events.csv"
if cmp -s "$W/base/set-short/telemetry.csv" "$W/set/set-short/telemetry.csv"; then
  echo "the sets changed nothing"; exit 1
fi
# the record: the seed, every set, the command that reproduces the run
grep -q '"seed": 9' "$W/set/set-short/run.json"
grep -q '"timeline\[0\].params.bias_deg_s=\*2"' "$W/set/set-short/run.json"
grep -q "reproduce .*--seed 9 --set environment.density=1000 --set 'environment.current\[0\].north=0.3 kn'" \
  "$W/set/set-short/summary.txt"
# --repeat 2: two runs, seeds 9 and 10, each its own directory and verdict
"$HB" test --quiet --out "$W/rep" "$S" --seed 9 --repeat 2 > "$W/rep.log"
grep -q '"seed": 9' "$W/rep/set-short-seed9/run.json"
grep -q '"seed": 10' "$W/rep/set-short-seed10/run.json"
test "$(grep -c '^OK ' "$W/rep.log")" = 2
echo "set_equivalence: ok"

#!/bin/sh
# input_files.sh HUGBENCH SOURCE_DIR WORK_DIR
#
# Input files that are not plain files, or that sit in the output folder
# (issue 15, items 2 and 3):
#  - a FIFO (no writer) or /dev/zero given as a scenario, a scenario's
#    vehicle or supply description, `run --vehicle`, `glide --vehicle`,
#    `sim --script`, `test --psu` is refused at once with exit 3 and its
#    path (a --dds-config or CYCLONEDDS_URI file: the run goes on without
#    DDS, saying so); `hugbench report DIR` with such record files ends and names them.
#    Every command runs under `timeout -k 5 20`: a hang fails (124, 137), it
#    never stalls the suite;
#  - an input file that is also the record's copy (OUT/vehicle.yaml for
#    `run --out OUT`, OUT/ID/scenario.yaml for `test --out OUT`) keeps its
#    bytes.
set -u
hb=$1 src=$2 work=$3
hug=$src/fixtures/vehicles/hug200.yaml
fail=0
rm -rf "$work" && mkdir -p "$work" || exit 1
fifo=$work/f.yaml
zero=$work/zero.yaml
mkfifo "$fifo" && ln -s /dev/zero "$zero" || exit 1

# expect CODE REGEX CMD...: CMD ends (within 20 s) with CODE and prints REGEX
expect() {
  want=$1 re=$2
  shift 2
  out=$(timeout -k 5 20 "$@" 2>&1)
  got=$?
  if [ "$got" -ne "$want" ] || ! printf '%s\n' "$out" | grep -Eq -- "$re"; then
    echo "FAIL: $* -> exit $got (want $want), output:" >&2
    printf '%s\n' "$out" | tail -n 8 >&2
    fail=1
  else
    echo "ok: $*"
  fi
}

# a scenario (the example of the loader tests) with its vehicle, and one
# line of it replaced
scenario() { # FILE VEHICLE [SED]
  sed -e "s|^vehicle:.*|vehicle: $2|" ${3:+-e "$3"} "$src/tests/scenario/data/example.yaml" >"$1"
}

for bad in "$fifo" "$zero"; do
  expect 3 "$bad: not a regular file" "$hb" test --out "$work/o1" "$bad"
  scenario "$work/s-vehicle.yaml" "$bad"
  # (the link to /dev/zero is refused sooner: it leads outside the project)
  expect 3 "not a regular file|outside the scenario's project" "$hb" test --out "$work/o2" "$work/s-vehicle.yaml"
  psu=$src/fixtures/scenarios/instruments/power-cycle-brownout.yaml
  sed -e "s|^vehicle:.*|vehicle: $hug|" -e "s|^    description:.*|    description: $bad|" "$psu" >"$work/s-psu.yaml"
  expect 3 "not a regular file|outside the scenario's project" "$hb" test --out "$work/o3" "$work/s-psu.yaml"
  expect 3 "$bad: not a regular file" "$hb" run --reference "--mission glide" --clock lockstep \
    --duration 2 --vehicle "$bad" --out "$work/o4"
  expect 3 "$bad: not a regular file" "$hb" glide --vehicle "$bad"
  expect 3 "$bad: not a regular file" "$hb" sim --vehicle "$hug" --script "$bad" --duration 1
  expect 3 "$bad: not a regular file" "$hb" test --psu "$bad" --out "$work/o5" "$psu"
  # a DDS configuration file Cyclone would block on or read for ever: the
  # run goes on without DDS, saying why
  expect 0 "DDS: --dds-config: $bad: not a regular file: the run goes on without DDS" \
    "$hb" test --quiet --out "$work/o6" --dds-config "file://$bad" "$src/tests/set/short.yaml"
  CYCLONEDDS_URI=$bad expect 0 "DDS: CYCLONEDDS_URI: $bad: not a regular file" \
    "$hb" test --quiet --out "$work/o7" "$src/tests/set/short.yaml"
done

# report: telemetry.csv a FIFO, run.json a link to /dev/zero
mkdir -p "$work/rec" && mkfifo "$work/rec/telemetry.csv" && ln -s /dev/zero "$work/rec/run.json" || exit 1
# (--out: a run.json that is not a regular file does not make a run directory)
expect 0 "rec/report.html" "$hb" report --out "$work/rec" "$work/rec"
for f in telemetry.csv run.json; do
  grep -q "rec/$f: not a regular file" "$work/rec/report.html" || {
    echo "FAIL: report.html does not name $f as not a regular file" >&2
    fail=1
  }
done

# item 2: the input is the record's copy
mkdir -p "$work/tr" && cp "$hug" "$work/tr/vehicle.yaml" || exit 1
expect 0 "" "$hb" run --reference "--mission glide" --clock lockstep --duration 2 \
  --vehicle "$work/tr/vehicle.yaml" --out "$work/tr"
cmp "$hug" "$work/tr/vehicle.yaml" || { echo "FAIL: run emptied its --vehicle" >&2; fail=1; }
# a hard link to the input is replaced, not written through
mkdir -p "$work/tr2" && cp "$hug" "$work/v.yaml" && ln "$work/v.yaml" "$work/tr2/vehicle.yaml" || exit 1
expect 0 "" "$hb" run --reference "--mission glide" --clock lockstep --duration 2 \
  --vehicle "$work/v.yaml" --out "$work/tr2"
cmp "$hug" "$work/v.yaml" || { echo "FAIL: run wrote through a link to its --vehicle" >&2; fail=1; }
mkdir -p "$work/ts/leak" || exit 1
sed -e "s|^vehicle:.*|vehicle: $hug|" "$src/fixtures/scenarios/leak.yaml" >"$work/ts/leak/scenario.yaml"
cp "$work/ts/leak/scenario.yaml" "$work/leak.orig"
expect 0 "" "$hb" test --out "$work/ts" "$work/ts/leak/scenario.yaml"
cmp "$work/leak.orig" "$work/ts/leak/scenario.yaml" || { echo "FAIL: test emptied its scenario" >&2; fail=1; }
exit $fail

#!/bin/sh
# hugbench compare and hugbench test --baseline (reports/README.md,
# "Comparing runs").  Usage: compare.sh MODE HUGBENCH SOURCE_DIR WORK_DIR
#   self      a run compared with itself: exit 0, verdict equal, every delta 0
#   drag      10 % more axial drag: exit 1, steady horizontal speed named
#   bad       a missing run.json, a malformed telemetry.csv: exit 3, file named
#   baseline  test --baseline: a stored run of the short dive passes, the
#             same with more drag fails (exit 1) and names the metrics in the
#             console, the JUnit testcase 'baseline' and compare.json
#   golden    the nominal scenario against fixtures/baselines (exit 0)
#   store     --store onto its own run is refused with the run untouched; a
#             link in the store folder is replaced, never written through;
#             FIFOs and /dev/zero as metrics.json, tolerances.txt, --tol-file
#             or an output are refused at once (each under a timeout that
#             only catches a hang)
set -eu
MODE=$1 HB=$2 SRC=$3 W=$4
rm -rf "$W" && mkdir -p "$W"
S=$SRC/tests/compare/dive.yaml
fail() { echo "FAIL: $*"; exit 1; }
run() { # run OUT [ARGS...]: the short dive into W/OUT
  out=$1; shift
  "$HB" test --quiet --no-dds --out "$W/$out" "$@" "$S" > "$W/$out.log" 2>&1 ||
    { cat "$W/$out.log"; fail "the run $out failed"; }
}
st() { # st FILE CMD...: runs CMD, its output into FILE, its exit status into $rc
  f=$1; shift
  set +e; "$@" > "$f" 2>&1; rc=$?; set -e
}
A=$W/a/compare-dive
case $MODE in
self)
  run a
  st "$W/out.txt" "$HB" compare --json "$W/c.json" --html "$W/c.html" "$A" "$A"
  cat "$W/out.txt"
  [ "$rc" = 0 ] || fail "exit $rc, expected 0"
  grep -q '^hugbench compare: equal$' "$W/out.txt" || fail "verdict not equal"
  grep -q '"verdict": "equal"' "$W/c.json" || fail "compare.json: verdict not equal"
  # every delta is 0 (or none: a value neither run has) and every row equal
  if grep '"delta"' "$W/c.json" | grep -v '"delta": 0\.0,\|"delta": null,'; then fail "a delta not 0"; fi
  if grep '"state"' "$W/c.json" | grep -v '"state": "equal"'; then fail "a row not equal"; fi
  grep -q '"name": "dive_horizontal_speed"' "$W/c.json" || fail "no dive_horizontal_speed row"
  xmllint --noout "$W/c.html" || fail "the HTML is not well-formed"
  if grep -q 'https\?://\|<script' "$W/c.html"; then fail "the HTML is not self-contained"; fi
  test "$(grep -c '<svg class="plot"' "$W/c.html")" = 4 || fail "not 4 plots"
  ;;
drag)
  run a
  run b --set 'vehicle.hull_hydrodynamics.cd_axial=*1.1'
  st "$W/out.txt" "$HB" compare --json "$W/c.json" "$A" "$W/b/compare-dive"
  cat "$W/out.txt"
  [ "$rc" = 1 ] || fail "exit $rc, expected 1"
  grep -q '^hugbench compare: differs; out of tolerance: .*dive_horizontal_speed' "$W/out.txt" ||
    fail "dive_horizontal_speed not named"
  grep -q '"verdict": "differs"' "$W/c.json" || fail "compare.json: verdict not differs"
  # a loose enough tolerance makes the same pair pass
  st "$W/loose.txt" "$HB" compare --quiet --tol dive_horizontal_speed=10% --tol depth.max_diff=100 \
       --tol depth.rms_diff=100 --tol pitch.max_diff=90 --tol pitch.rms_diff=90 \
       --tol speed.max_diff=1 --tol speed.rms_diff=1 --tol ballast.max_diff=900 \
       --tol ballast.rms_diff=900 --tol max_depth=50 --tol min_altitude=50 --tol dive_path_angle=5 --tol energy_used=50% \
       "$A" "$W/b/compare-dive"
  cat "$W/loose.txt"
  [ "$rc" = 0 ] || fail "with loose tolerances: exit $rc, expected 0"
  grep -q '^hugbench compare: within tolerance$' "$W/loose.txt" || fail "not within tolerance"
  ;;
bad)
  run a
  cp -r "$A" "$W/nojson" && rm "$W/nojson/run.json"
  st "$W/out1.txt" "$HB" compare "$A" "$W/nojson"
  cat "$W/out1.txt"
  [ "$rc" = 3 ] || fail "missing run.json: exit $rc, expected 3"
  grep -q "nojson/run.json: missing" "$W/out1.txt" || fail "run.json not named"
  cp -r "$A" "$W/badtel"
  sed -i '5s/.*/0.5,not-a-number/' "$W/badtel/telemetry.csv"
  st "$W/out2.txt" "$HB" compare "$W/badtel" "$A"
  cat "$W/out2.txt"
  [ "$rc" = 3 ] || fail "malformed telemetry.csv: exit $rc, expected 3"
  grep -q "badtel/telemetry.csv: line 5" "$W/out2.txt" || fail "telemetry.csv and its line not named"
  printf '{"scenario_id": "x",\n "seed": }\n' > "$W/nojson/run.json"
  st "$W/out3.txt" "$HB" compare "$A" "$W/nojson"
  cat "$W/out3.txt"
  [ "$rc" = 3 ] || fail "malformed run.json: exit $rc, expected 3"
  grep -q "nojson/run.json: line 2, column" "$W/out3.txt" || fail "run.json position not named"
  st "$W/out4.txt" "$HB" compare --signal no_such_column "$A" "$A"
  cat "$W/out4.txt"
  [ "$rc" = 3 ] || fail "unknown signal: exit $rc, expected 3"
  st "$W/out5.txt" "$HB" compare --tol 'max_depth=abc' "$A" "$A"
  [ "$rc" = 2 ] || fail "bad --tol: exit $rc, expected 2"
  ;;
baseline)
  run a
  "$HB" compare --store "$W/base/compare-dive" "$A" > /dev/null
  printf '# tighter than the default\ndive_horizontal_speed=0.5%%\n' > "$W/base/compare-dive/tolerances.txt"
  run ok --baseline "$W/base"
  grep -q 'baseline: equal to the baseline' "$W/ok.log" || fail "not equal to its baseline"
  grep -q '"verdict": "equal"' "$W/ok/compare-dive/compare.json" || fail "no compare.json"
  grep -q '<testcase name="baseline"' "$W/ok/junit.xml" || fail "no JUnit testcase baseline"
  if grep -q 'type="baseline"' "$W/ok/junit.xml"; then fail "the baseline testcase failed"; fi
  st "$W/drag.log" "$HB" test --quiet --no-dds --out "$W/drag" --baseline "$W/base" \
       --set 'vehicle.hull_hydrodynamics.cd_axial=*1.1' "$S"
  cat "$W/drag.log"
  [ "$rc" = 1 ] || fail "more drag against the baseline: exit $rc, expected 1"
  grep -q '^NOT OK ' "$W/drag.log" || fail "not NOT OK"
  grep -q 'baseline: differs .*out of tolerance: .*dive_horizontal_speed' "$W/drag.log" ||
    fail "console does not name dive_horizontal_speed"
  grep -q '<failure message="differs from the baseline: .*dive_horizontal_speed: .*tolerance 0.5%' \
    "$W/drag/junit.xml" || fail "JUnit does not name dive_horizontal_speed with its tolerance"
  xmllint --noout --schema "$SRC/tests/reports/junit.xsd" "$W/drag/junit.xml"
  grep -q '"verdict": "differs"' "$W/drag/compare-dive/compare.json" || fail "compare.json"
  # a scenario without a baseline: exit 3 naming the path, nothing started
  st "$W/none.log" "$HB" test --quiet --no-dds --out "$W/none" --baseline "$W/nowhere" "$S"
  cat "$W/none.log"
  [ "$rc" = 3 ] || fail "no baseline: exit $rc, expected 3"
  grep -q "$W/nowhere/compare-dive/run.json" "$W/none.log" || fail "the missing path not named"
  ;;
golden)
  st "$W/golden.log" "$HB" test --no-dds --out "$W/runs" --baseline "$SRC/fixtures/baselines" \
       "$SRC/fixtures/scenarios/nominal-glide-35.yaml"
  cat "$W/golden.log"
  [ "$rc" = 0 ] || fail "the nominal scenario differs from its baseline: exit $rc"
  grep -q 'baseline: \(equal to\|within tolerance of\) the baseline' "$W/golden.log" ||
    fail "no baseline line"
  test -f "$W/runs/nominal-glide-35/compare.json" || fail "no compare.json"
  ;;
store)
  run a
  ( cd "$A" && sha256sum run.json verdicts.json events.csv telemetry.csv ) > "$W/sums"
  st "$W/self.log" "$HB" compare --store "$A" "$A"
  cat "$W/self.log"
  [ "$rc" = 3 ] || fail "--store R R: exit $rc, expected 3"
  grep -q 'is the run directory .* itself' "$W/self.log" || fail "--store R R: no reason"
  ( cd "$A" && sha256sum -c --quiet "$W/sums" ) || fail "--store R R changed the run"
  ln -s "$A" "$W/alias"
  st "$W/alias.log" "$HB" compare --store "$W/alias" "$A"
  [ "$rc" = 3 ] || fail "--store LINK-TO-R R: exit $rc, expected 3"
  ( cd "$A" && sha256sum -c --quiet "$W/sums" ) || fail "--store LINK-TO-R R changed the run"
  # a link in the store folder: replaced, its target untouched
  mkdir -p "$W/store" && echo "victim" > "$W/victim.txt"
  ln -s ../victim.txt "$W/store/events.csv"
  ln -s ../victim.txt "$W/store/metrics.json"
  "$HB" compare --store "$W/store" "$A" > "$W/store.log" 2>&1 || { cat "$W/store.log"; fail "--store"; }
  [ "$(cat "$W/victim.txt")" = victim ] || fail "--store wrote through a link"
  [ ! -L "$W/store/events.csv" ] && cmp -s "$W/store/events.csv" "$A/events.csv" ||
    fail "events.csv not stored in place of the link"
  [ ! -L "$W/store/metrics.json" ] || fail "metrics.json still a link"
  if ls -a "$W/store" | grep -q '^\.[a-z].*\.[A-Za-z0-9]\{6\}$'; then fail "a temporary file left"; fi
  # readers refuse what is not a regular file, at once
  cp -r "$W/store" "$W/fifo" && rm "$W/fifo/metrics.json" && mkfifo "$W/fifo/metrics.json"
  st "$W/fifo.log" timeout 60 "$HB" compare "$W/fifo" "$A"
  cat "$W/fifo.log"
  [ "$rc" = 3 ] || fail "a FIFO metrics.json: exit $rc, expected 3"
  grep -q 'metrics.json: not a regular file (a FIFO)' "$W/fifo.log" || fail "the FIFO not named"
  mkdir -p "$W/zero" && cp -r "$W/store" "$W/zero/compare-dive"
  ln -s /dev/zero "$W/zero/compare-dive/tolerances.txt"
  st "$W/zero.log" timeout 60 "$HB" test --quiet --no-dds --out "$W/z" --baseline "$W/zero" "$S"
  cat "$W/zero.log"
  [ "$rc" = 1 ] || fail "tolerances.txt -> /dev/zero: exit $rc, expected 1 (the baseline check fails)"
  grep -q 'tolerances.txt: not a regular file (a device)' "$W/zero.log" || fail "/dev/zero not named"
  mkfifo "$W/tols.fifo"
  st "$W/tolfifo.log" timeout 60 "$HB" compare --tol-file "$W/tols.fifo" "$A" "$A"
  [ "$rc" = 3 ] || fail "--tol-file FIFO: exit $rc, expected 3"
  mkfifo "$W/out.fifo"
  st "$W/outfifo.log" timeout 60 "$HB" compare --json "$W/out.fifo" "$A" "$A"
  cat "$W/outfifo.log"
  [ "$rc" = 4 ] || fail "--json FIFO: exit $rc, expected 4"
  grep -q 'a FIFO that nobody reads' "$W/outfifo.log" || fail "--json FIFO: no reason"
  ;;
*) fail "unknown mode $MODE" ;;
esac
echo "PASS $MODE"

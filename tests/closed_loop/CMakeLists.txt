# Closed loop: hugbench run against the reference controller over vcan
# (run by the vcan runner; skipped, 77, outside it).  The glide at 30 deg,
# the thruster, the hybrid and the leak are scenarios now (scenario_suite,
# in-process; scenario_vcan runs the bus-level ones over vcan); their cases
# stay in closed_loop.py for a run by hand.
foreach(case glide35 watchdog determinism realtime)
  add_test(NAME closed_loop_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop.py ${case}
            $<TARGET_FILE:hugbench> $<TARGET_FILE:hugctl> ${PROJECT_SOURCE_DIR})
  set_tests_properties(closed_loop_${case} PROPERTIES LABELS "vcan" SKIP_RETURN_CODE 77
    TIMEOUT 900)
endforeach()

# The README's main job (bench/cli/main_run.sh runs it on vcan): the nominal 35
# deg scenario against hugctl over vcan in lockstep, with its report.  Not a
# test of the suite (label vcan-main).
add_test(NAME main_cycle
  COMMAND sh -c "[ -n \"$HUG_VCAN_IF\" ] || exit 77; rm -rf ${CMAKE_BINARY_DIR}/main && mkdir -p ${CMAKE_BINARY_DIR}/main && $<TARGET_FILE:hugbench> test --if \"$HUG_VCAN_IF\" --out ${CMAKE_BINARY_DIR}/main ${PROJECT_SOURCE_DIR}/fixtures/scenarios/nominal-glide-35.yaml > ${CMAKE_BINARY_DIR}/main/test.log 2>&1; rc=$?; cat ${CMAKE_BINARY_DIR}/main/test.log; exit $rc")
set_tests_properties(main_cycle PROPERTIES LABELS "vcan-main" SKIP_RETURN_CODE 77 TIMEOUT 900)

# Loop benchmarks (bench/perf/loop_bench.sh): not tests.
add_test(NAME bench_loop
  COMMAND sh -c "[ -n \"$HUG_VCAN_IF\" ] || exit 77; exec bash ${PROJECT_SOURCE_DIR}/bench/perf/loop_bench.sh $<TARGET_FILE:hugbench> $<TARGET_FILE:hugctl> \"$HUG_VCAN_IF\" 30")
set_tests_properties(bench_loop PROPERTIES LABELS "vcan-bench" SKIP_RETURN_CODE 77 TIMEOUT 900)

# The shipped scenarios (fixtures/scenarios) against the reference controller
# in lockstep: the whole suite on the in-process bus (the reports stay in
# build/scenario-reports), determinism, and the bus-level ones over vcan.
set(HUG_SCN_SH ${CMAKE_CURRENT_SOURCE_DIR}/scenarios.sh)
add_test(NAME scenario_suite
  COMMAND bash ${HUG_SCN_SH} suite $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/scenario-reports)
# it flies two scenarios at a time (suite -j 2), all in lockstep: two of the
# suite's processors, not the whole machine, so it need not wait for the rest
set_tests_properties(scenario_suite PROPERTIES LABELS "scenario" TIMEOUT 900 PROCESSORS 2)
add_test(NAME scenario_determinism
  COMMAND bash ${HUG_SCN_SH} determinism $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/determinism)
set_tests_properties(scenario_determinism PROPERTIES LABELS "scenario" TIMEOUT 300)
add_test(NAME scenario_sigkill
  COMMAND bash ${HUG_SCN_SH} sigkill $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sigkill)
set_tests_properties(scenario_sigkill PROPERTIES LABELS "scenario" TIMEOUT 120)
add_test(NAME scenario_diskfull
  COMMAND bash ${HUG_SCN_SH} diskfull $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/diskfull)
set_tests_properties(scenario_diskfull PROPERTIES LABELS "scenario" TIMEOUT 120)
add_test(NAME scenario_record
  COMMAND bash ${HUG_SCN_SH} record $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/record)
set_tests_properties(scenario_record PROPERTIES LABELS "scenario" TIMEOUT 300)
add_test(NAME scenario_traceclock
  COMMAND bash ${HUG_SCN_SH} traceclock $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/traceclock)
set_tests_properties(scenario_traceclock PROPERTIES LABELS "scenario" TIMEOUT 300)
# The lockstep protocol at the level of a run (lockstep.sh): a controller
# that stops answering in process; over vcan the handshake, a killed and a
# stopped hugctl, a second sender.
set(HUG_LOCKSTEP_SH ${CMAKE_CURRENT_SOURCE_DIR}/lockstep.sh)
add_test(NAME lockstep_hang
  COMMAND bash ${HUG_LOCKSTEP_SH} hang $<TARGET_FILE:hugbench> $<TARGET_FILE:hugctl> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lockstep-hang)
set_tests_properties(lockstep_hang PROPERTIES LABELS "scenario" TIMEOUT 120)
add_test(NAME lockstep_vcan
  COMMAND bash ${HUG_LOCKSTEP_SH} vcan $<TARGET_FILE:hugbench> $<TARGET_FILE:hugctl> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lockstep-vcan)
set_tests_properties(lockstep_vcan PROPERTIES LABELS "vcan" SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME scenario_vcan
  COMMAND bash ${HUG_SCN_SH} vcan $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/scenario-vcan)
set_tests_properties(scenario_vcan PROPERTIES LABELS "vcan" SKIP_RETURN_CODE 77 TIMEOUT 1200)

# An honest real time (realtime.sh): a real-time run whose loop fell behind
# (the bench stopped for 1 s) has the verdict error "not real time", exit 8;
# a scenario's realtime limits, and the command line's over them.
add_test(NAME realtime_honest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/realtime.sh $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/realtime)
set_tests_properties(realtime_honest PROPERTIES LABELS "scenario" TIMEOUT 180)

# Soak: 24 simulated hours of sawtooth dives in lockstep (a few minutes),
# with DDS and Modbus on: memory flat, no descriptor leaked, the run and its
# record complete (bench/perf/soak.sh; the 10-minute real-time soak is run by
# hand: bench/perf/soak.sh build/bench/hugbench realtime 600 OUT).
# In a sanitizer build, several times slower, the soak is 2 simulated hours:
# the same checks (memory, descriptors, the record) over five dive cycles,
# the dive, turn and climb that the 24 hours repeat, under the sanitizers'
# own.
if(HUG_SANITIZE OR HUG_TSAN)
  set(hug_soak_name soak_lockstep_2h)
  set(hug_soak_s 7200)
else()
  set(hug_soak_name soak_lockstep_24h)
  set(hug_soak_s 86400)
endif()
add_test(NAME ${hug_soak_name}
  COMMAND bash ${PROJECT_SOURCE_DIR}/bench/perf/soak.sh $<TARGET_FILE:hugbench> lockstep ${hug_soak_s} ${CMAKE_CURRENT_BINARY_DIR}/soak)
set_tests_properties(${hug_soak_name} PROPERTIES LABELS "soak" TIMEOUT 1800)
if(HUG_SANITIZE)
  set_property(TEST ${hug_soak_name} APPEND PROPERTY ENVIRONMENT HUG_SOAK_SANITIZED=1)
endif()
hug_pin_dds()

# Determinism under load (load.sh): the same lockstep scenario on a quiet
# machine and with every core busy and the controller stopped at random
# gives the same record, in process and over vcan.
set(HUG_LOAD_SH ${CMAKE_CURRENT_SOURCE_DIR}/load.sh)
add_test(NAME lockstep_load
  COMMAND bash ${HUG_LOAD_SH} inproc $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/load)
set_tests_properties(lockstep_load PROPERTIES LABELS "scenario" TIMEOUT 300)
add_test(NAME lockstep_load_vcan
  COMMAND bash ${HUG_LOAD_SH} vcan $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/load-vcan)
set_tests_properties(lockstep_load_vcan PROPERTIES LABELS "vcan" SKIP_RETURN_CODE 77 TIMEOUT 600)

# A max check that fails names its first sample out of the band, not only its
# peak: in summary.txt, verdicts.json (first_violation), JUnit and HTML.
add_test(NAME scenario_first_violation COMMAND sh -c [=[
o=$2/first-violation; rm -rf "$o"
"$1" test --quiet --no-dds --out "$o" --set 'checks[max-depth].band=[0, 150]' --set 'duration=10 min' \
  "$3/fixtures/scenarios/nominal-glide-35.yaml" >/dev/null; rc=$?
[ $rc -eq 1 ] || { echo "exit $rc, expected 1 (the check fails)" >&2; exit 1; }
d=$o/nominal-glide-35
grep -q "check max-depth .*FAIL .*actual 20[0-9.]* at 4[0-9.]* s; first out of the band at 3[0-9.]* s (150\.[0-9]*)" "$d/summary.txt" ||
  { echo "summary: $(grep max-depth "$d/summary.txt")" >&2; exit 1; }
/usr/bin/python3 - "$d/verdicts.json" <<'PY' || exit 1
import json, sys
c = [c for c in json.load(open(sys.argv[1]))["checks"] if c["id"] == "max-depth"][0]
fv = c["first_violation"]
assert fv and 150.0 < fv["value"] < 151.0 and fv["t_s"] < c["t_s"] - 60, c
ok = [c for c in json.load(open(sys.argv[1]))["checks"] if c["id"] == "no-fault"][0]
assert ok["first_violation"] is None, ok
PY
grep -q 'first out of the band at t = 3[0-9.]* s (150\.' "$o/junit.xml" || { echo "junit does not say" >&2; exit 1; }
grep -q 'first out of the band (s)' "$o/report.html" || { echo "report.html does not say" >&2; exit 1; }
echo "first violation: $(grep -o 'first out of the band at [0-9.]* s ([0-9.]*)' "$d/summary.txt")"]=]
  sh $<TARGET_FILE:hugbench> ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(scenario_first_violation PROPERTIES LABELS "scenario" TIMEOUT 120)

# A record is never written through a symbolic link: a link at summary.txt
# is replaced (its target untouched), one at telemetry.csv (trace.log,
# events.csv) refuses the run, exit 4, its target untouched.
add_test(NAME record_links COMMAND sh -c [=[
o=$2/record-links; rm -rf "$o"; mkdir -p "$o/a" "$o/b" || exit 1
echo victim > "$o/va"; echo victim > "$o/vb"
ln -s ../va "$o/a/summary.txt"; ln -s ../vb "$o/b/telemetry.csv"
run() { "$1" run --clock lockstep --reference "--mission glide --depth 10" --duration 5 --no-dds --quiet --out "$2"; }
run "$1" "$o/a" || { echo "a link at summary.txt: exit $?, expected 0" >&2; exit 1; }
[ "$(cat "$o/va")" = victim ] || { echo "summary.txt was written through the link" >&2; exit 1; }
[ -f "$o/a/summary.txt" ] && [ ! -L "$o/a/summary.txt" ] || { echo "summary.txt is not a file of its own" >&2; exit 1; }
run "$1" "$o/b" 2>"$o/b.err"; rc=$?
[ $rc -eq 4 ] || { echo "a link at telemetry.csv: exit $rc, expected 4" >&2; exit 1; }
[ "$(cat "$o/vb")" = victim ] || { echo "telemetry.csv was written through the link" >&2; exit 1; }
grep -q "telemetry.csv: cannot write: it is a symbolic link" "$o/b.err" || { cat "$o/b.err" >&2; exit 1; }
echo "record links: summary.txt replaced, telemetry.csv refused (exit 4), both targets untouched"]=]
  sh $<TARGET_FILE:hugbench> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(record_links PROPERTIES LABELS "scenario" TIMEOUT 60)

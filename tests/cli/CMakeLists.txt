# Command-line tests: the hugbench program as a user runs it.
set(HB $<TARGET_FILE:hugbench>)
set(X ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(SRC ${PROJECT_SOURCE_DIR})
set(HUG ${SRC}/fixtures/vehicles/hug200.yaml)

function(hug_cli name code regex)
  add_test(NAME cli_${name} COMMAND ${X} ${code} ${regex} ${ARGN})
  set_tests_properties(cli_${name} PROPERTIES LABELS "cli" TIMEOUT 120
    WORKING_DIRECTORY ${SRC})
endfunction()

hug_cli(help 0 "sim +open-loop" ${HB} --help)
hug_cli(glide_help 0 "Exit status" ${HB} glide --help)
hug_cli(sim_help 0 "Output columns" ${HB} sim --help)
hug_cli(no_command 2 "usage" ${HB})
hug_cli(unknown_command 2 "unknown command 'fly'" ${HB} fly)
hug_cli(bad_option 2 "hugbench glide: unrecognized option" ${HB} glide --nonsense)
hug_cli(bad_option_test 2 "hugbench test: unrecognized option '--bogus'" ${HB} test --bogus)
hug_cli(bad_number 2 "--angle: not a number: 'x'" ${HB} glide --angle x)
# Table 2's 35 deg row: 0.78 m/s (the angle of attack is the surfaces', 0.70 deg)
hug_cli(glide_table 0 "-35.00 +-450.0 +0.449. +0.700 .* 0.7800 " ${HB} glide --vehicle ${HUG})
hug_cli(glide_csv 0 "^path_angle_deg,ballast_cc" ${HB} glide --vehicle ${HUG} --format csv --sweep angle)
hug_cli(glide_ballast_sweep 0 "450.0 +0.449" ${HB} glide --vehicle ${HUG} --sweep ballast)
# a sweep step that is not positive is refused (it would never end)
hug_cli(glide_ballast_step_zero 2 "--step must be positive" ${HB} glide --vehicle ${HUG} --sweep ballast --step 0)
hug_cli(glide_ballast_step_negative 2 "--step must be positive" ${HB} glide --vehicle ${HUG} --sweep ballast --step -50)
hug_cli(glide_angle_step_zero 2 "--step must be positive" ${HB} glide --vehicle ${HUG} --sweep angle --step 0)
hug_cli(glide_slocum 0 "slocum-graver" ${HB} glide --vehicle ${SRC}/fixtures/vehicles/slocum-graver.yaml --angle 25)
hug_cli(glide_missing_vehicle 3 "nope.yaml: cannot open" ${HB} glide --vehicle nope.yaml)
hug_cli(glide_calibrate 0 "cd_axial: 0.089937" ${HB} glide --vehicle ${HUG}
        --calibrate 35:0.78 --thrust 500:0.46)
hug_cli(glide_calibrate_mixed 2 "two observations ZETA:ALPHA:VX .* or one ZETA:VX" ${HB} glide
        --vehicle ${HUG} --calibrate 35:0.78 --calibrate 30:6.9:0.67)
# --profile writes the hull's profile: the header, the nose and the tail on
# the axis, the length of Table 1 (1.97 m) from nose to tail, the radius of
# its 0.22 m diameter, a radius that never exceeds it
add_test(NAME cli_glide_profile COMMAND sh -c [=[
p=$1/profile.csv; rm -f "$p"
"$2" 0 "zeta" "$3" glide --vehicle "$4" --profile "$p" || exit 1
[ "$(head -1 "$p")" = "xi_m,x_body_m,radius_m" ] || { echo "header: $(head -1 "$p")" >&2; exit 1; }
awk -F, 'NR == 1 { next }
  NF != 3 { print "line " NR ": " NF " fields" > "/dev/stderr"; bad = 1 }
  { n++; if (n == 1) { x0 = $2; r0 = $3 } x1 = $2; r1 = $3; if ($3 > rmax) rmax = $3
    if (n > 1 && !($2 < xp)) { print "line " NR ": x_body not decreasing" > "/dev/stderr"; bad = 1 } xp = $2 }
  END {
    if (n < 100) { print n " rows" > "/dev/stderr"; exit 1 }
    if (r0 != 0) { print "the nose is not on the axis: " r0 > "/dev/stderr"; exit 1 }
    if (r1 > 0.02) { print "the tail ends at radius " r1 > "/dev/stderr"; exit 1 }
    L = x0 - x1; if (L < 1.965 || L > 1.975) { print "length " L " m, not 1.97" > "/dev/stderr"; exit 1 }
    if (rmax < 0.1099 || rmax > 0.1101) { print "largest radius " rmax " m, not 0.11" > "/dev/stderr"; exit 1 }
    printf "profile: %d rows, %.3f m long, radius %.3f m\n", n, L, rmax; exit bad }' "$p"]=]
  sh ${CMAKE_CURRENT_BINARY_DIR} ${X} ${HB} ${HUG})
set_tests_properties(cli_glide_profile PROPERTIES LABELS "cli" TIMEOUT 120 WORKING_DIRECTORY ${SRC})
hug_cli(sim_dive 0 "max depth 19[0-9]|max depth 20[0-9]" ${HB} sim --vehicle ${HUG}
        --script ${SRC}/fixtures/scripts/dive35.csv --duration 1100
        --out ${CMAKE_CURRENT_BINARY_DIR}/dive35.csv --summary)
hug_cli(sim_no_script 2 "--script is required" ${HB} sim)
hug_cli(sim_bad_number 3 "bad_number.csv:3: column 3" ${HB} sim --script ${SRC}/tests/data/scripts/bad_number.csv)
hug_cli(sim_bad_header 3 "bad_header.csv:1: expected the header" ${HB} sim --script ${SRC}/tests/data/scripts/bad_header.csv)
hug_cli(sim_decreasing 3 "decreasing.csv:3: times must be" ${HB} sim --script ${SRC}/tests/data/scripts/decreasing.csv)
hug_cli(sim_bad_out 4 "cannot write" ${HB} sim --script ${SRC}/fixtures/scripts/dive35.csv --out /nonexistent/dir/x.csv)
hug_cli(glide_bad_vehicle 3 "negative-mass.yaml:[0-9]+:[0-9]+: field 'masses.moving.mass'" ${HB} glide
        --vehicle ${SRC}/tests/data/vehicles/negative-mass.yaml)
hug_cli(sim_bad_vehicle 3 "unknown-key.yaml:[0-9]+:[0-9]+:" ${HB} sim --script ${SRC}/fixtures/scripts/dive35.csv
        --vehicle ${SRC}/tests/data/vehicles/unknown-key.yaml)
hug_cli(run_help 0 "--fault SPEC" ${HB} run --help)
hug_cli(run_bad_fault 2 "fault 'offset:DEPTH.DEPHT:1@1-2': message DEPTH has no data signal 'DEPHT'" ${HB} run --fault offset:DEPTH.DEPHT:1@1-2)
hug_cli(run_bad_clock 2 "--clock: realtime or lockstep" ${HB} run --clock fast)
hug_cli(run_bad_max_overruns 2 "--max-overruns: '0.5' is neither a count of overruns" ${HB} run --max-overruns 0.5)
hug_cli(run_bad_max_latency 2 "--max-latency: '0' is not a number of seconds" ${HB} run --max-latency 0)
hug_cli(test_bad_max_overruns 2 "--max-overruns: '101%' is neither" ${HB} test --max-overruns 101% x.yaml)
hug_cli(run_help_realtime 0 "8 a real-time run was not" ${HB} run --help)
# durations and step counts beyond the documented maximum (7 days; a step of
# at least 1e-6 s) are refused before anything starts
hug_cli(run_duration_huge 2 "hugbench run: --duration: 1e\\+308 s is not in \\(0, 604800\\] s" ${HB} run
        --reference "--mission glide" --clock lockstep --no-dds --duration 1e308 --out ${CMAKE_CURRENT_BINARY_DIR}/run-huge)
hug_cli(run_duration_8days 2 "--duration: 691200 s is not in" ${HB} run
        --reference "--mission glide" --clock lockstep --no-dds --duration 691200 --out ${CMAKE_CURRENT_BINARY_DIR}/run-huge)
hug_cli(run_step_tiny 2 "hugbench run: --step: 1e-300 s is shorter than 1e-06 s" ${HB} run
        --reference "--mission glide" --clock lockstep --no-dds --duration 1 --step 1e-300 --out ${CMAKE_CURRENT_BINARY_DIR}/run-huge)
hug_cli(run_lockstep_timeout_huge 2 "hugbench run: --lockstep-timeout: 1e\\+308 s is not below 1e6 s" ${HB} run
        --reference "--mission glide" --clock lockstep --no-dds --duration 1 --lockstep-timeout 1e308 --out ${CMAKE_CURRENT_BINARY_DIR}/run-huge)
hug_cli(sim_duration_huge 2 "hugbench sim: --duration: 1e\\+308 s is not in" ${HB} sim
        --script ${SRC}/fixtures/scripts/dive35.csv --duration 1e308 --out ${CMAKE_CURRENT_BINARY_DIR}/sim-huge.csv)
hug_cli(run_missing_interface 5 "nosuchcan0" ${HB} run --if nosuchcan0 --duration 1 --out ${CMAKE_CURRENT_BINARY_DIR}/run-noif)
hug_cli(report_runs 0 "4 run\\(s\\) ->" ${HB} report --junit ${CMAKE_CURRENT_BINARY_DIR}/r.xml
        --html ${CMAKE_CURRENT_BINARY_DIR}/r.html ${SRC}/tests/reports/data/pass ${SRC}/tests/reports/data/fail
        ${SRC}/tests/reports/data/xfail ${SRC}/tests/reports/data/aborted)
# report never writes into a folder that is not a run directory unless told
# where (--out): `hugbench report /` wrote /junit.xml
add_test(NAME cli_report_not_run_dir COMMAND sh -c [=[
d=$1/notrun; rm -rf "$1" && mkdir -p "$d" || exit 1
"$2" 2 "is not a run directory \(no run.json\)" "$3" report "$d" || exit 1
[ -z "$(ls -A "$d")" ] || { echo "report wrote into $d:" >&2; ls -A "$d" >&2; exit 1; }
"$2" 0 "1 run\(s\) -> $1/rep/junit.xml" "$3" report --out "$1/rep" "$d" || exit 1
[ -s "$1/rep/junit.xml" ] && [ -s "$1/rep/report.html" ] || { echo "no report in --out" >&2; exit 1; }
grep -q '<error message="run aborted: no run.json"' "$1/rep/junit.xml" ||
  { echo "the report of a folder that is not a run does not say so" >&2; exit 1; }
cp -r "$4" "$1/pass" && "$2" 0 "-> $1/pass/junit.xml" "$3" report "$1/pass" || exit 1
xmllint --noout --schema "$5/tests/reports/junit.xsd" "$1/pass/junit.xml" || exit 1
xmllint --noout "$1/pass/report.html" || exit 1
grep -q '<testsuites name="hugbench" tests="3" failures="0" errors="0"' "$1/pass/junit.xml" ||
  { echo "the run's junit.xml does not hold its three passed checks" >&2; exit 1; }
grep -q 'SCN-DIVE-35' "$1/pass/report.html" || { echo "report.html does not name the run" >&2; exit 1; }]=]
  sh ${CMAKE_CURRENT_BINARY_DIR}/report-dir ${X} ${HB} ${SRC}/tests/reports/data/pass ${SRC})
set_tests_properties(cli_report_not_run_dir PROPERTIES LABELS "cli" TIMEOUT 120 WORKING_DIRECTORY ${SRC})
hug_cli(report_missing 3 "nope" ${HB} report ${CMAKE_CURRENT_BINARY_DIR}/nope)
# the help says what the code does: report's and dbc's exit 3, the register
# map's version as the map serves it
hug_cli(report_help_exit 0 "3 a run directory's record is missing" ${HB} report --help)
hug_cli(dbc_help_exit 0 "3 --check: FILE is missing" ${HB} dbc --help)
add_test(NAME cli_modbus_map_version COMMAND sh -c [=[
v=$("$1" modbus-map --csv | sed -n 's/^input,[0-9]*,MAP_VERSION,.*register map version (\([0-9]*\)).*/\1/p')
[ -n "$v" ] || { echo "no MAP_VERSION in the map" >&2; exit 1; }
"$1" modbus-map --help | grep -q "(version $v, input register MAP_VERSION)" ||
  { echo "modbus-map --help does not give version $v:" >&2; "$1" modbus-map --help | head -3 >&2; exit 1; }
echo "modbus-map --help: version $v, as the map"]=] sh ${HB})
set_tests_properties(cli_modbus_map_version PROPERTIES LABELS "cli" TIMEOUT 60)

# ---------------------------------------------------------------------------
# hugbench test / suite: bad input is refused before anything starts.
# Each bad scenario file in tests/data/scenarios/ is a copy of
# fixtures/scenarios/leak.yaml with one fault.  hug_scn_bad(name regex
# SUBCOMMAND ARG...) runs `hugbench SUBCOMMAND --out OUT ARG...` with a fresh,
# empty OUT and passes when it exits 3, its output matches regex, it says
# "hugbench: nothing was started", and OUT is still empty afterwards (no run
# directory, no report).
set(SCN ${SRC}/tests/data/scenarios)
set(HUG_SCN_BAD_SH [=[
out=$1 x=$2 re=$3 hb=$4 sub=$5
shift 5
rm -rf "$out" && mkdir -p "$out" || exit 1
o=$("$x" 3 "$re" "$hb" "$sub" --out "$out" "$@")
rc=$?
printf '%s\n' "$o"
[ "$rc" -eq 0 ] || exit 1
if ! printf '%s\n' "$o" | grep -qx 'hugbench: nothing was started'; then
  echo "no 'hugbench: nothing was started' line" >&2
  exit 1
fi
if [ -n "$(ls -A "$out")" ]; then
  echo "$out is not empty after a refused run:" >&2
  ls -AR "$out" >&2
  exit 1
fi
]=])
function(hug_scn_bad name regex)
  add_test(NAME cli_${name} COMMAND sh -c "${HUG_SCN_BAD_SH}" sh
    ${CMAKE_CURRENT_BINARY_DIR}/refused/${name} ${X} ${regex} ${HB} ${ARGN})
  set_tests_properties(cli_${name} PROPERTIES LABELS "cli" TIMEOUT 120
    WORKING_DIRECTORY ${SRC})
endfunction()

# 1. not YAML.  libyaml reports the unclosed '[' of line 5 where it notices
#    it, at the ':' of the next line.
hug_scn_bad(scn_malformed_yaml
  "scenarios/malformed-yaml\\.yaml:6:7: YAML syntax error: did not find expected ',' or '\\]' \\(while parsing a flow sequence that starts at line 5, column 15\\)"
  test ${SCN}/malformed-yaml.yaml)
hug_scn_bad(scn_bad_indent
  "scenarios/bad-indent\\.yaml:13:4: YAML syntax error: did not find expected key"
  test ${SCN}/bad-indent.yaml)
# 2. unknown keys
hug_scn_bad(scn_unknown_top_key
  "scenarios/unknown-top-key\\.yaml:17:1: field 'priority': unknown key 'priority'"
  test ${SCN}/unknown-top-key.yaml)
hug_scn_bad(scn_unknown_check_key
  "scenarios/unknown-check-key\\.yaml:23:34: field 'checks\\[2\\]\\.severity': unknown key 'severity'"
  test ${SCN}/unknown-check-key.yaml)
# 3. unknown signal, with a suggestion
hug_scn_bad(scn_unknown_signal
  "scenarios/unknown-signal\\.yaml:21:120: field 'checks\\[0\\]\\.signal': unknown signal 'depht_m' \\(did you mean 'depth_m'\\?\\)"
  test ${SCN}/unknown-signal.yaml)
# 4. unit and range ('.' stands for the ';' of the message: ';' would split
#    the argument as a CMake list)
hug_scn_bad(scn_duration_in_m
  "scenarios/duration-in-m\\.yaml:15:29: field 'duration\\.unit': unit 'm' is not accepted for a time. use one of: s, ms, min, h"
  test ${SCN}/duration-in-m.yaml)
hug_scn_bad(scn_density_range
  "scenarios/density-range\\.yaml:9:20: field 'environment\\.density\\.value': density 5 kg/m\\^3 is not water"
  test ${SCN}/density-range.yaml)
# 5. checks that can never be evaluated
hug_scn_bad(scn_window_past_end
  "scenarios/window-past-end\\.yaml:24:71: field 'checks\\[3\\]\\.window': window \\[0, 1200\\] s ends after the run \\(duration 900 s\\)"
  test ${SCN}/window-past-end.yaml)
hug_scn_bad(scn_eventually_no_within
  "scenarios/eventually-no-within\\.yaml:23:5: field 'checks\\[2\\]': an eventually check needs 'within'"
  test ${SCN}/eventually-no-within.yaml)
hug_scn_bad(scn_band_inverted
  "scenarios/band-inverted\\.yaml:24:53: field 'checks\\[3\\]\\.band': band \\[100, 0\\]: lo is above hi"
  test ${SCN}/band-inverted.yaml)
# 6. timeline: unknown fault, unknown params keys (for a fault and for set)
hug_scn_bad(scn_unknown_fault
  "scenarios/unknown-fault\\.yaml:19:58: field 'timeline\\[0\\]\\.fault': unknown fault 'leek' \\(did you mean 'leak'\\?\\)"
  test ${SCN}/unknown-fault.yaml)
hug_scn_bad(scn_fault_params
  "scenarios/fault-params\\.yaml:19:80: field 'timeline\\[0\\]\\.params\\.bogus': 'bogus' is not a parameter of leak \\(known: duration\\)"
  test ${SCN}/fault-params.yaml)
hug_scn_bad(scn_set_params
  "scenarios/set-params\\.yaml:20:62: field 'timeline\\[1\\]\\.params\\.bogus': 'bogus' is not a parameter of set \\(known: current_scale "
  test ${SCN}/set-params.yaml)
# 7. fault_off before any fault_on
hug_scn_bad(scn_fault_off_first
  "scenarios/fault-off-first\\.yaml:19:58: field 'timeline\\[0\\]\\.fault': fault_off 'leak' with no fault_on of it before it"
  test ${SCN}/fault-off-first.yaml)
# 8. controller args that the reference controller rejects
hug_scn_bad(scn_controller_args
  "scenarios/controller-args\\.yaml:17:53: field 'controller\\.args': --depth: 'abc' is not a number"
  test ${SCN}/controller-args.yaml)
# 9. a suite with one good and one bad file: neither runs (OUT stays empty)
hug_scn_bad(suite_mixed
  "suite-mixed/b-bad\\.yaml:23:42: field 'checks\\[2\\]\\.signal': unknown signal 'depht_m'"
  suite -j 2 ${SCN}/suite-mixed)
# 10. command line
hug_scn_bad(test_missing_file "scenarios/nope\\.yaml: cannot open: No such file"
  test ${SCN}/nope.yaml)
add_test(NAME cli_suite_no_yaml COMMAND sh -c
  [=[rm -rf "$1" && mkdir -p "$1" && exec "$2" 3 "/no-yaml: no \*\.yaml scenario in it" "$3" suite --out "$1/out" "$1"]=]
  sh ${CMAKE_CURRENT_BINARY_DIR}/no-yaml ${X} ${HB})
set_tests_properties(cli_suite_no_yaml PROPERTIES LABELS "cli" TIMEOUT 120
  WORKING_DIRECTORY ${SRC})
hug_cli(test_no_file 2 "hugbench test: no scenario file" ${HB} test)
hug_cli(suite_no_folder 2 "hugbench suite: no folder" ${HB} suite)
hug_cli(test_jobs_zero 2 "hugbench test: -j: '0' is not a number of jobs in 1\\.\\.64" ${HB} test -j 0 ${SRC}/fixtures/scenarios/leak.yaml)

# Scenarios that run: hug_scn_ok(name regex file) runs `hugbench test --out
# OUT file` and passes when it exits 0, prints a line matching regex and the
# JUnit and HTML paths under OUT, and both files exist.
set(HUG_SCN_OK_SH [=[
out=$1 x=$2 re=$3 hb=$4
shift 4
rm -rf "$out" || exit 1
o=$("$x" 0 "$re" "$hb" test --out "$out" "$@")
rc=$?
printf '%s\n' "$o"
[ "$rc" -eq 0 ] || exit 1
for l in "  JUnit   $out/junit.xml" "  HTML    $out/report.html"; do
  if ! printf '%s\n' "$o" | grep -qxF -- "$l"; then
    echo "no line '$l'" >&2
    exit 1
  fi
done
[ -s "$out/junit.xml" ] && [ -s "$out/report.html" ] || { echo "no report written" >&2; exit 1; }
]=])
function(hug_scn_ok name regex)
  add_test(NAME cli_${name} COMMAND sh -c "${HUG_SCN_OK_SH}" sh
    ${CMAKE_CURRENT_BINARY_DIR}/runs-${name} ${X} ${regex} ${HB} ${ARGN})
  set_tests_properties(cli_${name} PROPERTIES LABELS "cli" TIMEOUT 300
    WORKING_DIRECTORY ${SRC})
endfunction()
hug_scn_ok(test_leak "^OK +leak +verdict pass +\\(expected pass\\)"
  ${SRC}/fixtures/scenarios/leak.yaml)
# expected to fail, and it does: the run is as expected, exit 0
hug_scn_ok(test_negative_expected "^OK +negative-depth-limit +verdict fail +\\(expected fail\\)"
  ${SRC}/fixtures/scenarios/negative-depth-limit.yaml)


# two scenarios at a time with Modbus: each job its own port (PORT, PORT + 1),
# none left without its server.  PORT is a free pair below the kernel's
# ephemeral range (ip_local_port_range), where no client socket of another
# test can take it meanwhile.
add_test(NAME cli_suite_modbus_ports COMMAND sh -c
  [=[rm -rf "$1" && p=$(/usr/bin/python3 -c 'import os,socket
lo=int(open("/proc/sys/net/ipv4/ip_local_port_range").read().split()[0])
for b in range(20000 + os.getpid() % 8000, lo - 1, 2):
    s=[socket.socket() for _ in (0, 1)]
    try:
        for k in (0, 1): s[k].bind(("127.0.0.1", b + k))
    except OSError: continue
    finally:
        for x in s: x.close()
    print(b); break') && [ -n "$p" ] || { echo "no free port pair below the ephemeral range"; exit 1; }
  o=$("$2" test -j 2 --modbus-listen 127.0.0.1:$p --out "$1" "$3/leak.yaml" "$3/thruster-only.yaml" 2>&1); rc=$?; printf '%s\n' "$o"; [ $rc -eq 0 ] && ! printf '%s\n' "$o" | grep -q "without Modbus"]=]
  sh ${CMAKE_CURRENT_BINARY_DIR}/suite-modbus ${HB} ${SRC}/fixtures/scenarios)
set_tests_properties(cli_suite_modbus_ports PROPERTIES LABELS "cli" TIMEOUT 300 WORKING_DIRECTORY ${SRC})

# A vehicle whose shifter travel the CAN protocol cannot carry (MS_STATUS.POSITION,
# MS_CMD.TARGET_POSITION: [-100, 100] mm in can_io/hug.dbc) is refused before a run.
hug_cli(run_shifter_beyond_dbc 3 "travel \\[-150, 150\\] mm is beyond the CAN protocol's \\[-100, 100\\] mm"
        ${HB} run --reference "--mission glide" --clock lockstep --duration 1 --no-dds --quiet
        --vehicle ${SRC}/tests/data/vehicles/wide-shifter.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/wide-shifter)

hug_pin_dds()

# Nothing listens beyond loopback unless asked (the Modbus server, DDS at its
# built-in loopback default, every socket of a run).
add_test(NAME cli_listen_loopback COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/listen.sh
  $<TARGET_FILE:hugbench> ${CMAKE_CURRENT_BINARY_DIR}/listen)
set_tests_properties(cli_listen_loopback PROPERTIES LABELS "security" TIMEOUT 60)

# Control characters from a file (a scenario title) are escaped in the
# summary (summary.txt; run prints the same text on the console).
add_test(NAME cli_summary_escape COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/escape.sh
  $<TARGET_FILE:hugbench> ${SRC} ${CMAKE_CURRENT_BINARY_DIR}/escape)
set_tests_properties(cli_summary_escape PROPERTIES LABELS "cli" TIMEOUT 120)

# The exit status of run: a record that could not be written (exit 4), a run
# interrupted by SIGINT or SIGTERM (130, 143).
foreach(mode diskfull sigint sigterm)
  add_test(NAME cli_run_exit_${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_exit.sh ${mode}
    $<TARGET_FILE:hugbench> ${CMAKE_CURRENT_BINARY_DIR}/run-exit-${mode})
  set_tests_properties(cli_run_exit_${mode} PROPERTIES LABELS "cli" TIMEOUT 180)
endforeach()

# The processes of a suite (processes.sh): none left behind by a kill -9; an
# interrupted suite reports the scenarios it did not run; one writer at a
# time in an output folder.
foreach(mode orphans sigint sigterm lock)
  add_test(NAME cli_suite_${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/processes.sh ${mode}
    $<TARGET_FILE:hugbench> ${SRC} ${CMAKE_CURRENT_BINARY_DIR}/suite-${mode})
  set_tests_properties(cli_suite_${mode} PROPERTIES LABELS "cli" TIMEOUT 180)
endforeach()

# Input files that are FIFOs or devices are refused at once (every command
# bounded by `timeout 20`), and an input that is also the record's copy
# keeps its bytes (issue 15, items 2 and 3).
add_test(NAME cli_limits COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/limits.sh ${HB} ${SRC}
  ${CMAKE_CURRENT_BINARY_DIR}/limits)
set_tests_properties(cli_limits PROPERTIES LABELS "cli" TIMEOUT 300)
add_test(NAME cli_input_files COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/input_files.sh ${HB} ${SRC}
  ${CMAKE_CURRENT_BINARY_DIR}/input-files)
set_tests_properties(cli_input_files PROPERTIES LABELS "cli" TIMEOUT 600 WORKING_DIRECTORY ${SRC})

# The starting state on the command line is range-checked before anything
# starts (issue 15, item 13): exit 2 with the option and its range.
set(RUN_RANGE ${HB} run --reference "--mission glide" --clock lockstep --duration 2 --vehicle ${HUG}
  --out ${CMAKE_CURRENT_BINARY_DIR}/run-range)
hug_cli(run_depth_huge 2 "--depth 1e\\+308 m is not in \\[0, 11000\\] m" ${RUN_RANGE} --depth 1e308)
hug_cli(run_depth_negative 2 "--depth -1 m is not in \\[0, 11000\\] m" ${RUN_RANGE} --depth -1)
hug_cli(run_density_zero 2 "--density 0 kg/m\\^3 is not in \\[900, 1100\\]" ${RUN_RANGE} --density 0)
hug_cli(run_seabed_negative 2 "--seabed -1 m is not in \\(0, 11000\\] m" ${RUN_RANGE} --seabed -1)
hug_cli(run_ballast_huge 2 "--ballast 1e\\+308 cc is outside .*buoyancy engine range \\[-450, 450\\] cc"
  ${RUN_RANGE} --ballast 1e308)
hug_cli(glide_density_zero 2 "--density 0 kg/m\\^3 is not in \\[900, 1100\\]" ${HB} glide --vehicle ${HUG} --density 0)

# test and suite have each their own help; a failing scenario's console line
# names its failed checks, with the band, the value and the first violation
hug_cli(test_help_own 0 "usage: hugbench test \\[OPTIONS\\] SCENARIO" ${HB} test --help)
hug_cli(suite_help_own 0 "usage: hugbench suite \\[OPTIONS\\] DIR.*" ${HB} suite --help)
add_test(NAME cli_test_help_differs COMMAND sh -c [=[
  t=$("$1" test --help) && s=$("$1" suite --help) || exit 1
  [ "$t" != "$s" ] || { echo "test and suite print the same help"; exit 1; }
  printf '%s\n' "$t" | grep -q -- '^  --shard K' && { echo "test --help lists --shard"; exit 1; }
  printf '%s\n' "$s" | grep -q -- '^  --shard K' || { echo "suite --help lacks --shard"; exit 1; }
  exit 0]=] sh ${HB})
set_tests_properties(cli_test_help_differs PROPERTIES LABELS "cli" TIMEOUT 60)
hug_cli(test_not_ok_names_check 1
  "^ +failed max-depth: expected max in \\[0, 20\\] m, actual [0-9.]+ m, first out of the band at t = [0-9.]+ s"
  ${HB} test --quiet --no-dds --out ${CMAKE_CURRENT_BINARY_DIR}/not-ok ${SRC}/fixtures/scenarios/nominal-glide-35.yaml
  --set "checks[max-depth].band[1]=20")

# glide and sim at their edges: a glide that cannot be is explained (the
# net weight, the water, the trim), the rows that can be are printed, the
# engine's range holds, negative ballasts are climbs, the start is in the water
hug_cli(glide_sea_water_hint 1
  "no steady dive at 35.00 deg: with the engine at -450 cc the vehicle is 0.904 kgf light in 1025.0 kg/m\\^3 water \\(it is trimmed for 998.0"
  ${HB} glide --vehicle ${HUG} --density 1025)
hug_cli(glide_neutral_hint 1 "no steady climb at 35.00 deg: .* heavy in 998.0 kg/m\\^3 water .*it cannot climb"
  ${HB} glide --vehicle ${HUG} --ballast 0)
hug_cli(glide_slocum_fresh_dives 1 "^ +-35.00 +-488.0 +1.70" ${HB} glide
  --vehicle ${SRC}/fixtures/vehicles/slocum-graver.yaml --density 1000)
hug_cli(glide_ballast_beyond_engine 2 "--ballast 1000 cc is beyond hug200's buoyancy engine, \\+/-450 cc"
  ${HB} glide --vehicle ${HUG} --ballast 1000)
hug_cli(glide_sweep_climbs 0 "^ +-450.0 +-0.4491 +35.50" ${HB} glide --vehicle ${HUG} --sweep ballast
  --from -450 --to -150 --step 150)
hug_cli(sim_above_surface 2 "--depth -5 m is not in \\[0, 11000\\] m" ${HB} sim --vehicle ${HUG}
  --script ${SRC}/fixtures/scripts/dive35.csv --depth -5)
hug_cli(sim_help_over_ground 0 "path_angle_deg, horizontal_m_s and vertical_m_s are over the ground" ${HB} sim --help)
add_test(NAME cli_sim_yaw_range COMMAND sh -c [=[
  printf 't_s,ballast_cc,shifter_mm,rudder_deg,rpm\n0,-450,0,25,1500\n' > turn.csv
  "$1" sim --vehicle "$2" --script turn.csv --duration 400 --depth 5 > turn-out.csv || exit 1
  awk -F, 'NR > 2 { n++; if ($8 < 0 || $8 >= 360) { print "yaw out of [0, 360): " $0; bad = 1; exit } }
           NR > 2 && $8 > 350 { high = 1 } NR > 2 && $8 < 10 { low = 1 }
           END { if (bad) exit 1; if (!high || !low) { print "the turn did not go round"; exit 1 } }' turn-out.csv]=]
  sh ${HB} ${HUG})
set_tests_properties(cli_sim_yaw_range PROPERTIES LABELS "cli" TIMEOUT 120 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
hug_cli(sim_summary_steady 0 "steady dive -3[45]\\.[0-9] deg, steady climb 3[45]\\.[0-9] deg" ${HB} sim
  --vehicle ${HUG} --script ${SRC}/fixtures/scripts/dive35.csv --duration 1100 --summary --out /dev/null)
# hugbench run over a water profile: the run keeps it and says so (the
# lake's surface density 997.93 kg/m^3, gsw.rho of its in-situ 22 degC: it
# was 998.17 while the file's temperatures were read as Conservative); a bad
# profile is refused before anything starts, with its position
add_test(NAME cli_run_water COMMAND sh -c [=[
  rm -rf w && "$1" run --reference "--mission glide --depth 30" --clock lockstep --duration 60 \
    --water "$2/fixtures/ocean/lake-summer.csv" --no-dds --quiet --out w || exit 1
  cmp -s w/water.csv "$2/fixtures/ocean/lake-summer.csv" || { echo "no water.csv in the run"; exit 1; }
  /usr/bin/python3 -c "import json,sys; w=json.load(open('w/run.json'))['water']; sys.exit(0 if w['kind']=='profile' and 997.8<w['surface_density']<998.1 else 1)" || { echo "run.json's water"; exit 1; }
  printf 'depth_m,conservative_temperature_degC,absolute_salinity_g_kg\n0,10,35\n5,x,35\n' > bad.csv
  "$1" run --reference "--mission glide" --clock lockstep --duration 2 --water bad.csv --no-dds --out w2 2> err.txt
  [ $? -eq 3 ] || { echo "a bad profile: not exit 3"; exit 1; }
  grep -q "^hugbench run: --water: bad.csv:3:3: 'x' is not a number" err.txt || { cat err.txt; exit 1; }
  [ ! -e w2/run.json ] || { echo "a run started"; exit 1; }
  exit 0]=] sh ${HB} ${SRC})
set_tests_properties(cli_run_water PROPERTIES LABELS "cli" TIMEOUT 120 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
hug_cli(run_water_and_density 2 "--density or --water, not both" ${HB} run --water x.csv --density 1000)
# the thruster fit after the drag fit: Figure 19's 0.46 m/s at 500 rpm (the
# HUG's open-water curve: its diameter)
hug_cli(glide_calibrate_thrust 0 "thruster.diameter: 0.08065. " ${HB} glide --vehicle ${HUG}
        --calibrate 35:0.78 --thrust 500:0.46)
# the linear analysis of a glide: stable longitudinal modes, a static margin,
# a steady turn; without the tail fins the glide diverges
# The shallowest glide is the least D/L over the angle of attack (a
# minimiser, not a sweep): a sweep in steps of 0.0001 deg around it finds no
# steady glide below it and one within 0.0002 deg above it; the README
# quotes it
add_test(NAME cli_glide_shallowest COMMAND sh -c [=[
out=$("$3" glide --vehicle "$4/fixtures/vehicles/hug200.yaml") || exit 1
z=$(printf '%s\n' "$out" | sed -n 's/.*shallowest dive: \([0-9.]*\) deg at an angle of attack of \([0-9.]*\) deg.*/\1/p')
[ -n "$z" ] || { printf '%s\n' "$out" >&2; echo "no shallowest dive printed" >&2; exit 1; }
lo=$(awk -v z="$z" 'BEGIN { printf "%.4f", z - 0.0010 }') hi=$(awk -v z="$z" 'BEGIN { printf "%.4f", z + 0.0010 }')
first=$("$3" glide --vehicle "$4/fixtures/vehicles/hug200.yaml" --sweep angle --from "$lo" --to "$hi" --step 0.0001 \
  --format csv 2>/dev/null | sed -n '2s/^-\([0-9.]*\),.*/\1/p')
[ -n "$first" ] || { echo "no steady glide between $lo and $hi deg" >&2; exit 1; }
awk -v f="$first" -v z="$z" 'BEGIN { exit !(f >= z - 0.00005 && f <= z + 0.0002) }' ||
  { echo "the first steady glide of the sweep is at $first deg, the shallowest printed $z deg" >&2; exit 1; }
tr '\n' ' ' <"$4/README.md" | grep -q "the shallowest glide is *$(printf %.2f "$z")°" ||
  { echo "README.md does not quote the shallowest glide, $(printf %.2f "$z") deg" >&2; exit 1; }
echo "shallowest dive $z deg; the sweep's first steady glide at $first deg"]=]
  sh ${CMAKE_CURRENT_BINARY_DIR} ${X} ${HB} ${SRC})
set_tests_properties(cli_glide_shallowest PROPERTIES LABELS "cli" TIMEOUT 120 WORKING_DIRECTORY ${SRC})
# (the static margin of the 35 deg dive is the README's figure, "Stability":
# the two stay in step)
add_test(NAME cli_glide_modes COMMAND sh -c [=[
want=$(tr '\n' ' ' <"$4/README.md" | grep -o 'static margin of *[0-9.]* mm ([0-9.]* % of the length) in the 35° dive' |
  head -1 | sed 's/static margin of *\([0-9.]*\) mm.*/\1/')
[ -n "$want" ] || { echo "README.md quotes no static margin for the 35 deg dive" >&2; exit 1; }
out=$("$3" glide --vehicle "$4/fixtures/vehicles/hug200.yaml" --angle 35 --modes) || exit 1
got=$(printf '%s\n' "$out" | sed -n 's/.*static margin \([0-9.-]*\) mm.*/\1/p' | head -1)
[ -n "$got" ] || { printf '%s\n' "$out" >&2; echo "no static margin printed" >&2; exit 1; }
awk -v g="$got" -v w="$want" 'BEGIN { d = g - w; if (d < 0) d = -d; exit !(d <= 0.5) }' ||
  { echo "static margin in the 35 deg dive $got mm, the README says $want mm" >&2; exit 1; }
echo "static margin $got mm (README: $want mm)"]=]
  sh ${CMAKE_CURRENT_BINARY_DIR} ${X} ${HB} ${SRC})
set_tests_properties(cli_glide_modes PROPERTIES LABELS "cli" TIMEOUT 120 WORKING_DIRECTORY ${SRC})
# The Slocum file's lateral divergence is said where the file is chosen (its
# header and fixtures/vehicles/README.md), with the figure the modes give.
add_test(NAME cli_glide_slocum_lateral COMMAND sh -c "
  out=$(\"$1\" glide --modes --angle 35 --vehicle \"$2/fixtures/vehicles/slocum-graver.yaml\") || exit 1
  d=$(printf '%s\\n' \"$out\" | sed -n 's/.*lateral modes.*DIVERGES, doubling \\([0-9.]*\\) s.*/\\1/p' | head -1)
  [ -n \"$d\" ] || { echo 'glide --modes shows no lateral divergence for slocum-graver'; exit 1; }
  grep -q \"LATERALLY UNSTABLE\" \"$2/fixtures/vehicles/slocum-graver.yaml\" &&
    grep -q \"doubling time $d s\" \"$2/fixtures/vehicles/slocum-graver.yaml\" ||
    { echo \"slocum-graver.yaml does not say its lateral motion doubles in $d s\"; exit 1; }
  grep -q \"slocum-graver.yaml.*laterally unstable.*doubling in $d s\" \"$2/fixtures/vehicles/README.md\" ||
    { echo \"fixtures/vehicles/README.md does not say it (doubling in $d s)\"; exit 1; }
  echo \"slocum-graver: lateral doubling $d s, said in its header and the vehicles README\"" _ ${HB} ${SRC})
set_tests_properties(cli_glide_slocum_lateral PROPERTIES LABELS "cli")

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
hug_cli(bad_option 2 "unrecognized option" ${HB} glide --nonsense)
hug_cli(bad_number 2 "--angle: not a number: 'x'" ${HB} glide --angle x)
# Table 2 rows: 35 deg -> 5.21 deg, 0.78 m/s; 30 deg -> 6.90 deg, 0.67 m/s
hug_cli(glide_table 0 "-35.00 +-450.0 +0.449. +5.210 .* 0.7800 " ${HB} glide --vehicle ${HUG})
hug_cli(glide_csv 0 "^path_angle_deg,ballast_cc" ${HB} glide --vehicle ${HUG} --format csv --sweep angle)
hug_cli(glide_ballast_sweep 0 "450.0 +0.449" ${HB} glide --vehicle ${HUG} --sweep ballast)
hug_cli(glide_slocum 0 "slocum-graver" ${HB} glide --vehicle ${SRC}/fixtures/vehicles/slocum-graver.yaml --angle 25)
hug_cli(glide_missing_vehicle 3 "nope.yaml: cannot open" ${HB} glide --vehicle nope.yaml)
hug_cli(glide_calibrate 0 "cd_axial: 0.0874" ${HB} glide --vehicle ${HUG}
        --calibrate 35:5.21:0.78 --calibrate 30:6.9:0.67 --thrust 500:0.46)
hug_cli(glide_profile 0 "zeta" ${HB} glide --vehicle ${HUG} --profile ${CMAKE_CURRENT_BINARY_DIR}/profile.csv)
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
hug_cli(run_missing_interface 5 "nosuchcan0" ${HB} run --if nosuchcan0 --duration 1 --out ${CMAKE_CURRENT_BINARY_DIR}/run-noif)
hug_cli(report_runs 0 "4 run\\(s\\) ->" ${HB} report --junit ${CMAKE_CURRENT_BINARY_DIR}/r.xml
        --html ${CMAKE_CURRENT_BINARY_DIR}/r.html ${SRC}/tests/reports/data/pass ${SRC}/tests/reports/data/fail
        ${SRC}/tests/reports/data/xfail ${SRC}/tests/reports/data/aborted)
hug_cli(report_missing 3 "nope" ${HB} report ${CMAKE_CURRENT_BINARY_DIR}/nope)

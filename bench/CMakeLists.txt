find_package(Threads REQUIRED)
# The hugbench program and the bench library it is built from.
add_library(hug_bench STATIC
  src/vehicle.c
  src/units.c
  src/calibrate.c
  src/ring.c
  src/rt.c
  src/writer.c
  src/scenario.c
  src/faults.c
  src/signals.c
  src/eval.c
  src/psu.c)
target_include_directories(hug_bench PUBLIC include PRIVATE src)
# the bench's own fixtures: a place scenario files may name (scenario.c)
target_compile_definitions(hug_bench PRIVATE HUG_BENCH_FIXTURES="${PROJECT_SOURCE_DIR}/fixtures")
target_link_libraries(hug_bench PUBLIC hug_plant hug_can_io hug_refctl PkgConfig::CYAML PkgConfig::MODBUS Threads::Threads PRIVATE hug_warnings)

# run.json / verdicts.json are written with Debian's libjansson (as the
# report reader reads them); the git revision is recorded in run.json.
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty
  OUTPUT_VARIABLE HUG_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HUG_GIT_REV)
  set(HUG_GIT_REV unknown)
endif()
add_executable(hugbench
  src/main.c
  src/record.c
  src/cmd_report.c
  src/cmd_glide.c
  src/cmd_sim.c
  src/cmd_dbc.c
  src/cmd_run.c
  src/cmd_test.c
  src/cmd_monitor.c
  src/cmd_modbus.c
  src/live.c
  src/mbio.c
  src/psu_link.c
  src/session.c)
# the Modbus server (bench/MODBUS.md) with Debian's libmodbus (PkgConfig::MODBUS,
# found in the top-level CMakeLists.txt)
target_link_libraries(hugbench PRIVATE hug_bench hug_can_io hug_reports hug_fixtures hug_refctl hug_dds PkgConfig::MODBUS
  PkgConfig::JANSSON Threads::Threads hug_warnings)
target_compile_definitions(hugbench PRIVATE HUG_GIT_REVISION="${HUG_GIT_REV}"
  HUG_HUGCTL_PATH="$<TARGET_FILE:hugctl>")

add_executable(plant_bench src/plant_bench.c)
target_link_libraries(plant_bench PRIVATE hug_bench hug_fixtures hug_warnings)

add_executable(can_bench src/can_bench.c)
target_link_libraries(can_bench PRIVATE hug_can_io hug_warnings)

add_executable(can_rtt_bench src/can_rtt_bench.c)
target_link_libraries(can_rtt_bench PRIVATE hug_can_io Threads::Threads hug_warnings)
target_compile_definitions(can_rtt_bench PRIVATE _DEFAULT_SOURCE)
# Run it on vcan with:
#   HUG_VCAN_LABEL='^vcan-bench$' tests/vcan/run-vcan.sh build -V
# (a benchmark, not a test: outside the vcan runner it is skipped).
add_test(NAME bench_can_rtt COMMAND sh -c "[ -n \"$HUG_VCAN_IF\" ] || exit 77; exec $<TARGET_FILE:can_rtt_bench> \"$HUG_VCAN_IF\"")
set_tests_properties(bench_can_rtt PROPERTIES LABELS "vcan-bench" SKIP_RETURN_CODE 77 TIMEOUT 300)

# DDS latency next to ddsperf (a benchmark, not a test):
#   CYCLONEDDS_URI=file://$PWD/tests/dds/cyclonedds-lo.xml build/bench/dds_bench 10
add_executable(dds_bench src/dds_bench.c)
target_link_libraries(dds_bench PRIVATE hug_dds hug_warnings)

# Modbus round trips against a bare libmodbus server (a benchmark):
#   build/bench/modbus_bench PORT 10   (a bench serving --modbus-listen 127.0.0.1:PORT)
# and bench/modbus_loop_bench.sh: the loop's wake latency with a client polling every register.
add_executable(modbus_bench src/modbus_bench.c)
target_link_libraries(modbus_bench PRIVATE PkgConfig::MODBUS Threads::Threads hug_warnings)

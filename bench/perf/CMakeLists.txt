# Benchmark programs (README.md); they print figures, they are not tests.
# Built into build/bench/ beside hugbench.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(plant_bench src/plant_bench.c)
target_link_libraries(plant_bench PRIVATE hug_bench_config hug_bench_paths hug_warnings)

add_executable(can_bench src/can_bench.c)
target_link_libraries(can_bench PRIVATE hug_can_io hug_warnings)

add_executable(can_rtt_bench src/can_rtt_bench.c)
target_link_libraries(can_rtt_bench PRIVATE hug_can_io Threads::Threads hug_warnings)
# Run it on vcan with:
#   HUG_VCAN_LABEL='^vcan-bench$' tests/vcan/run-vcan.sh build -V
# (a benchmark, not a test: outside the vcan runner it is skipped).
add_test(NAME bench_can_rtt COMMAND sh -c "[ -n \"$HUG_VCAN_IF\" ] || exit 77; exec $<TARGET_FILE:can_rtt_bench> \"$HUG_VCAN_IF\"")
set_tests_properties(bench_can_rtt PROPERTIES LABELS "vcan-bench" SKIP_RETURN_CODE 77 TIMEOUT 300)
# System calls per lockstep control cycle of the bench and of hugctl
# (bench/perf/syscall_bench.sh; strace), on vcan like the one above.
add_test(NAME bench_syscalls COMMAND sh -c "[ -n \"$HUG_VCAN_IF\" ] || exit 77; exec bash ${PROJECT_SOURCE_DIR}/bench/perf/syscall_bench.sh $<TARGET_FILE:hugbench> $<TARGET_FILE:hugctl> \"$HUG_VCAN_IF\"")
set_tests_properties(bench_syscalls PROPERTIES LABELS "vcan-bench" SKIP_RETURN_CODE 77 TIMEOUT 900)

# DDS latency next to ddsperf (a benchmark, not a test):
#   CYCLONEDDS_URI=file://$PWD/tests/dds/cyclonedds-lo.xml build/bench/dds_bench 10
add_executable(dds_bench src/dds_bench.c)
target_link_libraries(dds_bench PRIVATE hug_dds hug_warnings)

# Modbus round trips against a bare libmodbus server (a benchmark):
#   build/bench/modbus_bench PORT 10   (a bench serving --modbus-listen 127.0.0.1:PORT)
# and bench/perf/modbus_loop_bench.sh: the loop's wake latency with a client polling every register,
# and under a connection storm (build/bench/modbus_bench --storm PORT SECONDS 1000).
add_executable(modbus_bench src/modbus_bench.c)
target_link_libraries(modbus_bench PRIVATE PkgConfig::MODBUS Threads::Threads hug_warnings)

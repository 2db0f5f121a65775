# The bench supply over Modbus (bench/io/include/hug/bench_psu.h): description
# files, the client against the simulated supply hugpsu
# (fixtures/instruments) on a free port of 127.0.0.1 and over Modbus RTU on
# pseudo-terminals, and Debian's mbpoll reading the same registers.
hug_test(test_psu test_psu_rtu.c)
target_link_libraries(test_psu PRIVATE Threads::Threads m)
target_compile_definitions(test_psu PRIVATE HUG_PSU_PATH="$<TARGET_FILE:hugpsu>"
  HUG_MBPOLL="/usr/bin/mbpoll")
add_dependencies(test_psu hugpsu)
set_tests_properties(test_psu PROPERTIES LABELS "unit;psu" TIMEOUT 120)



# The scenarios that drive the supply (fixtures/scenarios/instruments), against hugpsu.
add_test(NAME psu_scenarios COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/psu_scenarios.sh
  $<TARGET_FILE:hugbench> $<TARGET_FILE:hugpsu> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/psu-scenarios)
set_tests_properties(psu_scenarios PROPERTIES LABELS "psu;scenario;tsan" TIMEOUT 300)
hug_pin_dds()

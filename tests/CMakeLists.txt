# Every test that may start a bench or a monitor talks DDS on loopback only:
# hug_pin_dds() (called at the end of each tests/ folder) gives every test of
# the folder CYCLONEDDS_URI = tests/dds/cyclonedds-lo.xml (interface lo, no
# multicast, peer 127.0.0.1).
set(HUG_DDS_LO "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/tests/dds/cyclonedds-lo.xml")
# In a ThreadSanitizer build every test also gets the suppressions of
# tests/tsan.supp (each one says why it is there).
set(HUG_TSAN_ENV "TSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/tsan.supp:halt_on_error=0:exitcode=66:second_deadlock_stack=1")
# The long tests, with their seconds on 2 cores (the larger of the plain and
# the sanitizer build's): ctest's COST, so that a first run (a fresh clone,
# no Testing/Temporary/CTestCostData.txt yet) starts them first rather than
# in test order, where one of them would end the run alone.  Later runs use
# the times ctest measured.
set(HUG_TEST_COSTS
  vcan_uml_a=300 vcan_uml_b=300 campaign_local=100 soak_lockstep_24h=95
  campaign_slurm=95 scenario_suite=80 soak_lockstep_2h=40 fuzz_build=35
  report_chromium=32 campaign_sensitivity=31 psu_scenarios=27 report_junit=23
  dds_run_tworuns=22 slurm_cluster=20 test_plant=19 lockstep_load=18
  test_modbus=17 realtime_honest=15 scenario_determinism=15)
# The label "long": the tests that, under the sanitizers, spend minutes
# repeating at length what shorter tests already run there (48-run
# campaigns, the real Slurm daemons, the reports read by Chromium and
# junitparser).
# CI's sanitizer stage leaves them out (.ci/sanitizers: -LE); they run in
# every plain suite, and `ctest --test-dir build-asan -L long` runs them
# sanitized.
set(HUG_LONG_TESTS campaign_local campaign_slurm campaign_sensitivity report_chromium
  report_junit slurm_cluster)
# hug_costs() (called at the end of each tests/ folder, by hug_pin_dds() or
# by itself) gives the folder's tests of HUG_TEST_COSTS their COST, and
# those of HUG_LONG_TESTS the label "long".
macro(hug_costs)
  get_property(_hug_tests DIRECTORY PROPERTY TESTS)
  foreach(_t IN LISTS _hug_tests)
    foreach(_c IN LISTS HUG_TEST_COSTS)
      if(_c MATCHES "^${_t}=([0-9]+)$")
        set_property(TEST ${_t} PROPERTY COST ${CMAKE_MATCH_1})
      endif()
    endforeach()
    if(_t IN_LIST HUG_LONG_TESTS)
      get_property(_l TEST ${_t} PROPERTY LABELS)
      if(NOT "long" IN_LIST _l)
        set_property(TEST ${_t} APPEND PROPERTY LABELS long)
      endif()
    endif()
  endforeach()
endmacro()
macro(hug_pin_dds)
  hug_costs()
  get_property(_hug_tests DIRECTORY PROPERTY TESTS)
  foreach(_t IN LISTS _hug_tests)
    set_property(TEST ${_t} APPEND PROPERTY ENVIRONMENT "${HUG_DDS_LO}")
    if(HUG_TSAN)
      set_property(TEST ${_t} APPEND PROPERTY ENVIRONMENT "${HUG_TSAN_ENV}")
    endif()
  endforeach()
endmacro()

# cmocka unit tests, one executable per file, registered with ctest.
# HUG_SOURCE_DIR lets tests find fixtures/ from any build directory.
function(hug_test name)
  add_executable(${name} ${name}.c ${ARGN})
  target_link_libraries(${name} PRIVATE hug_bench hug_can_io PkgConfig::CMOCKA hug_warnings)
  target_compile_definitions(${name} PRIVATE HUG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "unit" TIMEOUT 300
    ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endfunction()

# Tests that need a CAN interface: they read the interface name from
# HUG_VCAN_IF and exit 77 (skipped) without it.  The test 'vcan' (tests/vcan)
# runs them all with -L vcan on a vcan interface: natively where the kernel
# can create one, otherwise inside User-Mode Linux.
function(hug_vcan_test name)
  add_executable(${name} ${name}.c ${ARGN})
  target_link_libraries(${name} PRIVATE hug_bench hug_can_io PkgConfig::CMOCKA hug_warnings)
  target_compile_definitions(${name} PRIVATE HUG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "vcan" SKIP_RETURN_CODE 77 TIMEOUT 120
    ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endfunction()

hug_test(test_hull)
hug_test(test_plant)
hug_test(test_seabed)
hug_test(test_glide)
hug_test(test_stability)
hug_test(test_rt)
set_property(TEST test_rt APPEND PROPERTY LABELS tsan) # the loop's thread beside the writer and the feed
# the allocation counter replaces malloc: the compiler must not assume it knows malloc
target_compile_options(test_rt PRIVATE -fno-builtin)
# one executable of two files: what the vehicle loader reads, what it refuses
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_vehicle_file.c)
  hug_test(test_vehicle_file test_vehicle_file_bad.c)
endif()
add_subdirectory(cli)
add_subdirectory(layers)
add_subdirectory(style)
add_subdirectory(can)
add_subdirectory(protocol)
add_subdirectory(vcan)
add_subdirectory(controller)
add_subdirectory(closed_loop)
add_subdirectory(thirdparty)
add_subdirectory(reports)
add_subdirectory(compare)
add_subdirectory(scenario)
add_subdirectory(run)
add_subdirectory(set)
add_subdirectory(dds)
add_subdirectory(modbus)
add_subdirectory(psu)
add_subdirectory(fuzz)
add_subdirectory(slurm)
add_subdirectory(campaign)
add_subdirectory(water)

# DDS on loopback (tests/dds): the publisher and subscriber, and runs
# watched by hugbench monitor.
add_executable(test_dds dds/test_dds.c)
target_link_libraries(test_dds PRIVATE hug_dds PkgConfig::CMOCKA m hug_warnings)
add_test(NAME test_dds COMMAND test_dds)
set_tests_properties(test_dds PROPERTIES LABELS "unit;tsan" TIMEOUT 120
  ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
# the monitor's layouts, without DDS (tests/dds/test_monitor_view.c)
add_executable(test_monitor_view dds/test_monitor_view.c ${PROJECT_SOURCE_DIR}/bench/cli/src/monitor_view.c)
target_include_directories(test_monitor_view PRIVATE ${PROJECT_SOURCE_DIR}/bench/cli/src)
target_link_libraries(test_monitor_view PRIVATE hug_dds hug_bench_core hug_can_io hug_can_ctl PkgConfig::CMOCKA m hug_warnings)
add_test(NAME test_monitor_view COMMAND test_monitor_view)
set_tests_properties(test_monitor_view PROPERTIES LABELS "unit" TIMEOUT 60
  ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
foreach(case csv late ros2 nodds sigint peergone loopback screen plain tworuns usage)
  add_test(NAME dds_run_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dds/dds_run.py ${case}
            $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/dds-runs)
  set_tests_properties(dds_run_${case} PROPERTIES LABELS "dds" TIMEOUT 300)
endforeach()
# Under ThreadSanitizer (label tsan): the runs whose threads meet in other
# ways -- a late and a vanishing peer, two runs on one domain, the loopback
# pin, a signal mid-run, a refused option.  The others differ from these in
# what the monitor prints or how the topics are named (csv, screen, plain,
# ros2), or have no feed thread at all (nodds): the same threads, already
# seen by these.
foreach(case late sigint peergone loopback tworuns usage)
  set_property(TEST dds_run_${case} APPEND PROPERTY LABELS tsan)
endforeach()
# The standard ROS 2 messages of a run with --ros2-names --native-names, read
# by a subscriber built from their IDL and Cyclone alone (tests/dds/ros2_std_sub.c)
add_executable(ros2_std_sub dds/ros2_std_sub.c)
target_link_libraries(ros2_std_sub PRIVATE hug_ros2_types CycloneDDS::ddsc hug_warnings)
add_test(NAME dds_run_ros2std
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dds/dds_run.py ros2std
          $<TARGET_FILE:hugbench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/dds-runs
          $<TARGET_FILE:ros2_std_sub>)
set_tests_properties(dds_run_ros2std PROPERTIES LABELS "dds;tsan" TIMEOUT 300)
hug_pin_dds()

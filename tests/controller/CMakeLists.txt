# The reference controller (fixtures/controller).

# Its logic, with synthetic frames: no CAN interface.
hug_test(test_controller test_controller_frames.c test_controller_mission.c)
target_link_libraries(test_controller PRIVATE hug_refctl)

# The program's command line: exit 0 (--help), 2 (bad command line),
# 3 (no such CAN interface; also where the kernel has no CAN at all).
add_test(NAME controller_cli_help COMMAND hugctl --help)
add_test(NAME controller_cli_usage
  COMMAND sh -c "for a in '--bogus' '--mission nope' '--clock fast' '--angle x' '--cycles 0' '--depth -5' '--ready-fd x' '--ready-fd 999' 'extra'; do $<TARGET_FILE:hugctl> $a 2>/dev/null; rc=$?; [ $rc -eq 2 ] || { echo \"hugctl $a: exit $rc, expected 2\"; exit 1; }; done")
add_test(NAME controller_cli_no_interface
  COMMAND sh -c "$<TARGET_FILE:hugctl> --if hugnone0; rc=$?; [ $rc -eq 3 ] || { echo \"exit $rc, expected 3\"; exit 1; }")
set_tests_properties(controller_cli_help controller_cli_usage controller_cli_no_interface
  PROPERTIES LABELS "unit" TIMEOUT 60)

# The program over vcan (run by the vcan runner): the timing contract with
# the bench, lockstep and real time, signals, safety exit codes.
hug_vcan_test(test_hugctl_vcan)
target_compile_definitions(test_hugctl_vcan PRIVATE HUGCTL_PATH="$<TARGET_FILE:hugctl>")
add_dependencies(test_hugctl_vcan hugctl)

hug_pin_dds()

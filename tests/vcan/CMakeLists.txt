# vcan runner.
#
# The test `vcan` runs every test labelled exactly "vcan" (hug_vcan_test) on a
# virtual CAN interface with run-vcan.sh: natively where the kernel can create
# one, otherwise inside User-Mode Linux, booted once for all of them.  It is
# labelled "vcan-runner", not "vcan", and run-vcan.sh selects with -L '^vcan$'
# (-L is a regular expression): it never runs itself.  Outside the runner the
# vcan-labelled tests find HUG_VCAN_IF unset and are skipped (77).
#
#   ctest --test-dir build -R '^vcan_' -V           the runner, with its output
#   tests/vcan/run-vcan.sh build [-R NAME] [-V]      the same, by hand

# Self-test of the vcan environment: raw CAN sockets, can-utils, python-can
# and canmatrix on $HUG_VCAN_IF.
hug_vcan_test(test_vcan_selftest)

# Two runner tests, one per way, each skipped (77) where the other applies:
# the test list then says which way the vcan tests ran.
# Natively the tests share the host's vcan0, so they run in one runner,
# alone (RUN_SERIAL).  Inside User-Mode Linux each runner boots its own
# kernel with its own vcan0, and one UML runs its tests one after another on
# one CPU: two runners, each with its share (the longest test alone in one),
# run side by side, so the vcan tests take about half the wall time.
set(HUG_VCAN_UML_FIRST "^(scenario_vcan|closed_loop_glide35)$")
add_test(NAME vcan_native COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-vcan.sh ${CMAKE_BINARY_DIR})
set_tests_properties(vcan_native PROPERTIES LABELS "vcan-runner" TIMEOUT 1800 SKIP_RETURN_CODE 77
  RUN_SERIAL TRUE
  ENVIRONMENT "HUG_CTEST=${CMAKE_CTEST_COMMAND};HUG_VCAN_MODE=native;HUG_VCAN_TIMEOUT=1700")
# A UML's every system call is a round of context switches between its
# kernel and the process: shared with other tests, a batch waits on each one
# and takes two to three times as long.  The two batches therefore run alone,
# side by side: `a` asks for two processors and `b` for one, which is the
# suite's three (README: ctest -j3), and both start first (their COST), so
# nothing else runs beside them; the other tests follow, three at a time.
set(hug_uml_procs_a 2)
set(hug_uml_procs_b 1)
foreach(part a b)
  if(part STREQUAL "a")
    set(select -R ${HUG_VCAN_UML_FIRST})
  else()
    set(select -E ${HUG_VCAN_UML_FIRST})
  endif()
  add_test(NAME vcan_uml_${part}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-vcan.sh ${CMAKE_BINARY_DIR} ${select})
  set_tests_properties(vcan_uml_${part} PROPERTIES LABELS "vcan-runner" TIMEOUT 1800
    SKIP_RETURN_CODE 77 PROCESSORS ${hug_uml_procs_${part}}
    ENVIRONMENT "HUG_CTEST=${CMAKE_CTEST_COMMAND};HUG_VCAN_MODE=uml;HUG_VCAN_TIMEOUT=1700")
endforeach()

hug_pin_dds()

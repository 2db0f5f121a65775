# hugbench compare and the baseline check of test/suite (reports/README.md,
# "Comparing runs"): short in-process lockstep runs, and the golden run of the
# nominal scenario against fixtures/baselines.
foreach(mode self drag bad baseline golden store)
  if(mode STREQUAL "golden")
    set(name baseline_golden)
  elseif(mode STREQUAL "baseline")
    set(name baseline_check)
  else()
    set(name compare_${mode})
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compare.sh ${mode} $<TARGET_FILE:hugbench>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${mode})
  set_tests_properties(${name} PROPERTIES LABELS "cli;reports" TIMEOUT 120)
endforeach()

hug_test(test_compare)
target_link_libraries(test_compare PRIVATE hug_reports m)
set_tests_properties(test_compare PROPERTIES LABELS "unit;reports")

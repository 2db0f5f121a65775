# --set, --seed, --repeat and the suite's selection (fixtures/scenarios/SETTING.md).
hug_test(test_set)
add_test(NAME set_equivalence
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/set_equivalence.sh $<TARGET_FILE:hugbench>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/equivalence)
add_test(NAME set_suite_select
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite_select.sh $<TARGET_FILE:hugbench>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/select)
add_test(NAME set_refused
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/set_refused.sh $<TARGET_FILE:hugbench>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/refused)
set_tests_properties(set_equivalence set_suite_select set_refused PROPERTIES LABELS "cli" TIMEOUT 300)

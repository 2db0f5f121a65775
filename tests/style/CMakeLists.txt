# The C style (README, "Style"): every C file as clang-format leaves it, none
# over 1000 lines, no function over 120 (check-style.sh says how each is
# measured), and the check failing where it should.
add_test(NAME style_check COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check-style.sh ${PROJECT_SOURCE_DIR})
add_test(NAME style_check_catches
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/catches.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/catches)
set_tests_properties(style_check style_check_catches PROPERTIES LABELS "unit" TIMEOUT 300)

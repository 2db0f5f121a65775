# The stratified, compressible ocean (fixtures/ocean/README.md): TEOS-10 in
# the plant against Debian's python3-gsw, the water profile loader, the
# buoyancy budget.
add_executable(water_eval water_eval.c)
target_link_libraries(water_eval PRIVATE hug_bench_config hug_plant hug_warnings)
add_test(NAME water_oracle
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/water_oracle.py
          $<TARGET_FILE:water_eval> ${PROJECT_SOURCE_DIR})
set_tests_properties(water_oracle PROPERTIES LABELS "plant" TIMEOUT 300)
hug_test(test_water)

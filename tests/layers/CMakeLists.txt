# The bench's rooms depend one way only, and bench/core links nothing but
# plant and can_io (bench/README.md; check-layers.sh says what is checked).
add_test(NAME bench_layers
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check-layers.sh ${PROJECT_SOURCE_DIR}
    $<TARGET_FILE:hug_bench_core> $<TARGET_FILE:hug_plant> $<TARGET_FILE:hug_can_io>
    $<TARGET_FILE:hug_bench_run>
    core=$<TARGET_FILE:hug_bench_core> refctl=$<TARGET_FILE:hug_refctl>
    config=$<TARGET_FILE:hug_bench_config> io=$<TARGET_FILE:hug_bench_io>
    run=$<TARGET_FILE:hug_bench_run> campaign=$<TARGET_FILE:hug_bench_campaign>)
# ... and the check itself fails where it should
add_test(NAME bench_layers_catches
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/catches.sh ${PROJECT_SOURCE_DIR}
    $<TARGET_FILE:hug_plant> $<TARGET_FILE:hug_can_io> ${CMAKE_C_COMPILER} ${CMAKE_CURRENT_BINARY_DIR}/catches)
set_tests_properties(bench_layers bench_layers_catches PROPERTIES LABELS "unit" TIMEOUT 300)

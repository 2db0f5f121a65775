# Closed loop: hugbench run against the reference controller over vcan
# (run by the vcan runner; skipped, 77, outside it).
foreach(case glide35 glide30 thruster hybrid watchdog leak determinism realtime)
  add_test(NAME closed_loop_${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop.py ${case}
            $<TARGET_FILE:hugbench> $<TARGET_FILE:hugctl> ${PROJECT_SOURCE_DIR})
  set_tests_properties(closed_loop_${case} PROPERTIES LABELS "vcan" SKIP_RETURN_CODE 77
    TIMEOUT 900)
endforeach()

# The README's main job (bench/main_run.sh runs it on vcan): not a test.
add_test(NAME main_cycle
  COMMAND sh -c "[ -n \"$HUG_VCAN_IF\" ] || exit 77; exec $<TARGET_FILE:hugbench> run --if \"$HUG_VCAN_IF\" --clock lockstep --duration 2500 --until-done --out ${CMAKE_BINARY_DIR}/run --quiet --controller '$<TARGET_FILE:hugctl> --mission glide --depth 200 --angle 35'")
set_tests_properties(main_cycle PROPERTIES LABELS "vcan-main" SKIP_RETURN_CODE 77 TIMEOUT 900)

# Loop benchmarks (bench/loop_bench.sh): not tests.
add_test(NAME bench_loop
  COMMAND sh -c "[ -n \"$HUG_VCAN_IF\" ] || exit 77; exec bash ${PROJECT_SOURCE_DIR}/bench/loop_bench.sh $<TARGET_FILE:hugbench> $<TARGET_FILE:hugctl> \"$HUG_VCAN_IF\" 30")
set_tests_properties(bench_loop PROPERTIES LABELS "vcan-bench" SKIP_RETURN_CODE 77 TIMEOUT 900)

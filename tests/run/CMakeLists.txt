# bench/run as a library (bench/run/README.md): its stages one at a time,
# two runs in one process, and what bench/cli makes of a run (its options,
# the exit codes of its outcomes, the stop token).
hug_test(test_run_stages)
hug_test(test_run_twice)
hug_test(test_run_options ${PROJECT_SOURCE_DIR}/bench/cli/src/run_options.c)
target_include_directories(test_run_options PRIVATE ${PROJECT_SOURCE_DIR}/bench/cli/src)
hug_pin_dds()

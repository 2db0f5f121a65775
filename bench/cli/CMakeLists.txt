# hugbench: main and one file per subcommand (README.md).  The program
# stays at build/bench/hugbench, where the README and the scripts find it.
add_executable(hugbench
  src/main.c
  src/cli_common.c
  src/run_options.c
  src/cmd_report.c
  src/cmd_compare.c
  src/cmd_glide.c
  src/cmd_sim.c
  src/cmd_dbc.c
  src/cmd_run.c
  src/cmd_test.c
  src/test_jobs.c
  src/cmd_campaign.c
  src/cmd_monitor.c
  src/monitor_view.c
  src/cmd_modbus.c)
set_target_properties(hugbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
target_link_libraries(hugbench PRIVATE hug_bench_campaign hug_bench_run hug_bench_io hug_bench_config hug_bench_core
  hug_can_io hug_reports hug_bench_paths hug_refctl hug_dds PkgConfig::GSL Threads::Threads hug_warnings)

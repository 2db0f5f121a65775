# The real-time core: the step, faults, checks, signals, rings (README.md).
# It links plant and can_io only: no allocation, no files, no threads.
add_library(hug_bench_core STATIC
  src/rt.c
  src/faults.c
  src/eval.c
  src/signals.c
  src/ring.c)
# reports/include for the telemetry signals' table (hug/rpt_signals.def,
# header only: the format of the record the reports read; nothing linked)
target_include_directories(hug_bench_core PUBLIC include ${PROJECT_SOURCE_DIR}/reports/include)
target_link_libraries(hug_bench_core PUBLIC hug_plant hug_can_io PRIVATE hug_warnings)

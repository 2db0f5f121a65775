# The real-time core: the step, faults, checks, signals, rings (README.md).
# It links plant and can_io only: no allocation, no files, no threads.
add_library(hug_bench_core STATIC
  src/rt.c
  src/rt_init.c
  src/rt_latency.c
  src/faults.c
  src/eval.c
  src/signals.c
  src/ring.c
  ${CMAKE_CURRENT_BINARY_DIR}/bench_version_rev.c)
# reports/include for the telemetry signals' table (hug/rpt_signals.def,
# header only: the format of the record the reports read; nothing linked)
target_include_directories(hug_bench_core PUBLIC include ${PROJECT_SOURCE_DIR}/reports/include)
# The version and the git revision (bench_version.h), taken at build time:
# hug_revision runs at every build and rewrites the source only when the
# revision changed.
add_custom_target(hug_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_version_rev.c
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/version/revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/bench_version_rev.c
  COMMENT "git revision" VERBATIM)
add_dependencies(hug_bench_core hug_revision)
target_link_libraries(hug_bench_core PUBLIC hug_plant hug_can_io PRIVATE hug_warnings)

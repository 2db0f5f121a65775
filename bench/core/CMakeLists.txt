# The real-time core: the step, faults, checks, signals, rings (README.md).
# It links plant and can_io only: no allocation, no files, no threads.
add_library(hug_bench_core STATIC
  src/rt.c
  src/faults.c
  src/eval.c
  src/signals.c
  src/ring.c)
target_include_directories(hug_bench_core PUBLIC include)
target_link_libraries(hug_bench_core PUBLIC hug_plant hug_can_io PRIVATE hug_warnings)

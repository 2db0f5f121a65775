# One run from set-up to summary (README.md), its writer, record and live feed.
# run.json / verdicts.json are written with Debian's libjansson (as the
# report reader reads them); the version and git revision of the build
# (bench_version.h) are recorded in run.json.
add_library(hug_bench_run STATIC
  src/session.c
  src/options.c
  src/setup.c
  src/open.c
  src/bus.c
  src/canctl.c
  src/devices.c
  src/controller.c
  src/timeline.c
  src/clock.c
  src/loop_lockstep.c
  src/loop_realtime.c
  src/stop.c
  src/rundir.c
  src/summary.c
  src/writer.c
  src/record.c
  src/live.c)
target_include_directories(hug_bench_run PUBLIC include)
target_compile_definitions(hug_bench_run PRIVATE HUG_HUGCTL_PATH="$<TARGET_FILE:hugctl>")
target_link_libraries(hug_bench_run PUBLIC hug_bench_io hug_bench_config hug_bench_core hug_can_ctl hug_can_io
  hug_refctl hug_dds hug_bench_paths PRIVATE PkgConfig::JANSSON Threads::Threads hug_warnings)

# One run from set-up to summary (README.md), its writer, record and live feed.
# run.json / verdicts.json are written with Debian's libjansson (as the
# report reader reads them); the git revision is recorded in run.json.
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty
  OUTPUT_VARIABLE HUG_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HUG_GIT_REV)
  set(HUG_GIT_REV unknown)
endif()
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
target_compile_definitions(hug_bench_run PRIVATE HUG_GIT_REVISION="${HUG_GIT_REV}"
  HUG_HUGCTL_PATH="$<TARGET_FILE:hugctl>")
target_link_libraries(hug_bench_run PUBLIC hug_bench_io hug_bench_config hug_bench_core hug_can_ctl hug_can_io
  hug_refctl hug_dds hug_fixtures PRIVATE PkgConfig::JANSSON Threads::Threads hug_warnings)

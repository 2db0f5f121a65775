# The bench, one folder per role (bench/README.md).  Layers, top to bottom:
#   cli -> campaign -> run -> {config, io} -> {core, refctl} -> {plant, can_io}
# with reports/ and dds/ beside.  A folder includes and links only the
# folders below it; tests/bench_layers checks that core links nothing but
# plant and can_io.
# Where the shipped fixtures are (the default HUG vehicle file, scenarios,
# water profiles), so that the programs' defaults work from any directory.
# A path only: the bench links no target of fixtures/ (tests/layers checks).
add_library(hug_bench_paths INTERFACE)
target_compile_definitions(hug_bench_paths INTERFACE HUG_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
add_subdirectory(core)
add_subdirectory(refctl)
add_subdirectory(config)
add_subdirectory(io)
add_subdirectory(run)
add_subdirectory(campaign)
add_subdirectory(cli)
add_subdirectory(perf)

# Every bench library, for the tests and the fixtures' programs that use
# more than one room.
add_library(hug_bench INTERFACE)
target_link_libraries(hug_bench INTERFACE hug_bench_run hug_bench_io hug_bench_config hug_bench_core)

# bench/core links plant and can_io only (its README); tests/layers checks
# its symbols, this its link interface.
get_target_property(_hug_core_links hug_bench_core LINK_LIBRARIES)
foreach(_l IN LISTS _hug_core_links)
  if(NOT _l MATCHES "^(hug_plant|hug_can_io|hug_warnings)$")
    message(FATAL_ERROR "bench/core links ${_l}: it may link hug_plant and hug_can_io only")
  endif()
endforeach()

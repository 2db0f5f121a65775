# The bench, one folder per role (bench/README.md).  Layers, top to bottom:
#   cli -> run -> {config, io} -> core -> {plant, can_io}
# with reports/ and dds/ beside.  A folder includes and links only the
# folders below it; tests/bench_layers checks that core links nothing but
# plant and can_io.
find_package(Threads REQUIRED)
add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(io)
add_subdirectory(run)
add_subdirectory(cli)
add_subdirectory(perf)

# Every bench library, for the tests and the fixtures' programs that use
# more than one room.
add_library(hug_bench INTERFACE)
target_link_libraries(hug_bench INTERFACE hug_bench_run hug_bench_io hug_bench_config hug_bench_core)

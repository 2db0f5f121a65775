# Bench I/O over Modbus (README.md): the server (bench/MODBUS.md), the
# bench power supply's client and the link that drives it during a run.
add_library(hug_bench_io STATIC
  src/mbio.c
  src/psu.c
  src/psu_link.c)
target_include_directories(hug_bench_io PUBLIC include)
target_link_libraries(hug_bench_io PUBLIC hug_bench_config hug_bench_core PkgConfig::MODBUS Threads::Threads
  PRIVATE hug_warnings)

# The hugbench program and the bench library it is built from.
add_library(hug_bench STATIC
  src/vehicle.c
  src/units.c
  src/calibrate.c)
target_include_directories(hug_bench PUBLIC include PRIVATE src)
target_link_libraries(hug_bench PUBLIC hug_plant PkgConfig::CYAML PRIVATE hug_warnings)

add_executable(hugbench
  src/main.c
  src/cmd_glide.c
  src/cmd_sim.c
  src/cmd_dbc.c)
target_link_libraries(hugbench PRIVATE hug_bench hug_can_io hug_warnings)

add_executable(plant_bench src/plant_bench.c)
target_link_libraries(plant_bench PRIVATE hug_bench hug_warnings)

add_executable(can_bench src/can_bench.c)
target_link_libraries(can_bench PRIVATE hug_can_io hug_warnings)

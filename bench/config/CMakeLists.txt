# Everything that reads a file: vehicles, scenarios, supply descriptions,
# units and calibration (README.md); src/yaml.c is the YAML machinery the
# three file loaders share (hug/bench_yaml.h).
add_library(hug_bench_config STATIC
  src/vehicle.c
  src/scenario.c
  src/scenario_schema.c
  src/scenario_checks.c
  src/set.c
  src/psu_desc.c
  src/units.c
  src/calibrate.c
  src/yaml.c
  src/input.c
  src/water.c)
target_include_directories(hug_bench_config PUBLIC include)
# the bench's own fixtures: a place scenario files may name (scenario.c)
target_compile_definitions(hug_bench_config PRIVATE HUG_BENCH_FIXTURES="${PROJECT_SOURCE_DIR}/fixtures")
# hug_refctl: the scenario loader checks the reference controller's arguments
target_link_libraries(hug_bench_config PUBLIC hug_bench_core hug_plant hug_refctl PkgConfig::CYAML
  PRIVATE hug_warnings)

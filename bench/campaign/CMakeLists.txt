# Campaigns of scenario runs (README.md): the campaign file's loader and
# expansion, the job pool (suite -j and campaign run -j), the local runner
# of `hugbench test` children, the merge into
# campaign.json and junit.xml.  Above run: it uses config (scenario sets)
# and reports (the runs' records).
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl) # truncnormal draws (inverse normal CDF)
add_library(hug_bench_campaign STATIC
  src/campaign.c
  src/runner.c
  src/pool.c
  src/results.c
  src/plan.c)
target_include_directories(hug_bench_campaign PUBLIC include)
# the plan records the hugbench that made it (its version and revision)
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty
  OUTPUT_VARIABLE HUG_CAMP_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
target_compile_definitions(hug_bench_campaign PRIVATE HUG_VERSION="${PROJECT_VERSION}"
  HUG_GIT_REVISION="$<IF:$<BOOL:${HUG_CAMP_GIT_REV}>,${HUG_CAMP_GIT_REV},unknown>")
target_link_libraries(hug_bench_campaign PUBLIC hug_bench_config hug_plant
  PRIVATE hug_reports PkgConfig::JANSSON PkgConfig::GSL hug_warnings m)

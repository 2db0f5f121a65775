# Campaigns of scenario runs (README.md): the campaign file's loader and
# expansion, the job pool (suite -j and campaign run -j), the local runner
# of `hugbench test` children, the merge into
# campaign.json and junit.xml.  Above run: it uses config (scenario sets)
# and reports (the runs' records).
add_library(hug_bench_campaign STATIC
  src/campaign.c
  src/words.c
  src/runner.c
  src/pool.c
  src/results.c
  src/plan.c)
target_include_directories(hug_bench_campaign PUBLIC include)
target_link_libraries(hug_bench_campaign PUBLIC hug_bench_config hug_plant
  PRIVATE hug_reports PkgConfig::JANSSON PkgConfig::GSL hug_warnings m)

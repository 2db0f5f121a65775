# hug_reports: run directory -> JUnit XML + one self-contained HTML file.
# JSON (run.json, verdicts.json) is read with Debian's libjansson-dev.
add_library(hug_reports STATIC
  src/load.c
  src/xml.c
  src/junit.c
  src/html.c
  src/svg.c
  src/plot.c
  src/compare.c
  src/compare_html.c
  src/campaign_html.c
  src/files.c
  src/signals.c)
target_include_directories(hug_reports PUBLIC include PRIVATE src)
# hug_can_io for the message table's value names (the controller's fault bits)
target_link_libraries(hug_reports PRIVATE PkgConfig::JANSSON hug_can_io hug_warnings m)

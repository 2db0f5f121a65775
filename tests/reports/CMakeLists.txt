# hug_reports: loading run directories (fixtures in data/), JUnit XML checked
# against junit.xsd with xmllint, self-contained HTML.
hug_test(test_reports)
target_link_libraries(test_reports PRIVATE hug_reports)
set_tests_properties(test_reports PROPERTIES LABELS "unit;reports")

hug_pin_dds()
hug_test(test_campaign_report)
target_link_libraries(test_campaign_report PRIVATE hug_reports)
set_tests_properties(test_campaign_report PROPERTIES LABELS "unit;reports")

# The reports as their consumers read them: the HTML in headless Chromium
# (its DOM checked; skipped without chromium), the JUnit file with junitparser.
foreach(mode chromium junit)
  add_test(NAME report_${mode}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_view.sh ${mode} $<TARGET_FILE:hugbench>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/view-${mode})
  set_tests_properties(report_${mode} PROPERTIES LABELS "cli;reports" TIMEOUT 180
    SKIP_RETURN_CODE 77)
endforeach()

hug_test(test_rpt_files)
target_link_libraries(test_rpt_files PRIVATE hug_reports)
set_tests_properties(test_rpt_files PROPERTIES LABELS "unit;reports")

hug_costs()

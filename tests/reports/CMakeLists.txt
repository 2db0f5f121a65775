# hug_reports: loading run directories (fixtures in data/), JUnit XML checked
# against junit.xsd with xmllint, self-contained HTML.
hug_test(test_reports)
target_link_libraries(test_reports PRIVATE hug_reports)
set_tests_properties(test_reports PROPERTIES LABELS "unit;reports")

hug_pin_dds()
hug_test(test_campaign_report)
target_link_libraries(test_campaign_report PRIVATE hug_reports)
set_tests_properties(test_campaign_report PROPERTIES LABELS "unit;reports")

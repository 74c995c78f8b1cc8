# Tests of the report generator (reports/): Markdown tables, the method aliases, the
# whole pipeline on a reduced configuration. Whether the committed reports/ is current is a
# CI check (scripts/check-report.sh), not a test: it needs the whole study.
abcirl_add_test(reports_tests
  SOURCES markdown_test.cpp labels_test.cpp end_to_end_test.cpp calibration_section_test.cpp
          figure_checks.cpp
  LIBS abcirl::report abcirl::experiments nlohmann_json::nlohmann_json)
# The end-to-end test runs the real commands.
add_dependencies(reports_tests abcirl abcirl-report)
target_compile_definitions(reports_tests PRIVATE
  ABCIRL_EXECUTABLE="$<TARGET_FILE:abcirl>"
  ABCIRL_REPORT_EXECUTABLE="$<TARGET_FILE:abcirl-report>")

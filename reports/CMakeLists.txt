# The report generator: result tables in, reports/REPORT.md, COSTS.md and
# figures/*.svg out. The logic is a library so that tests drive it directly; headers live in
# src/ because the source fingerprint (third_party/cmake/SourceFingerprint.cmake) covers
# reports/src.
add_library(abcirl_report_lib
  src/aggregate.cpp src/calibration_section.cpp src/claims.cpp src/figures.cpp src/gnuplot.cpp src/markdown.cpp
  src/report.cpp src/results.cpp src/statistics.cpp
  src/switching_section.cpp)
add_library(abcirl::report ALIAS abcirl_report_lib)
target_include_directories(abcirl_report_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(abcirl_report_lib
  PUBLIC abcirl::analysis abcirl::controllers
  PRIVATE nlohmann_json::nlohmann_json abcirl_options)

add_executable(abcirl-report src/main.cpp)
target_link_libraries(abcirl-report PRIVATE abcirl_report_lib CLI11::CLI11 abcirl_options)

# The report generator: result tables in (through abcirl::results), reports/REPORT.md,
# APPENDIX.md, COSTS.md and figures/*.svg out. The logic is a library so that tests drive it
# directly.
add_library(abcirl_report_lib
  src/bandwidth.cpp src/calibration_curves.cpp src/calibration_section.cpp src/claims.cpp src/comparison.cpp
  src/figures.cpp src/figures_entropy.cpp src/figures_epsilon.cpp src/figures_model.cpp
  src/figures_r2.cpp src/gnuplot.cpp src/headline_figure.cpp src/labels.cpp src/limitations_section.cpp src/markdown.cpp src/pit_figure.cpp src/recovery_section.cpp src/report.cpp src/report_claims.cpp
  src/report_files.cpp src/report_header.cpp src/entropy_section.cpp src/epsilon_section.cpp
  src/ground_truth_section.cpp src/r2_section.cpp src/summary.cpp
  src/switching_section.cpp src/closed_loop_section.cpp src/identifiability_section.cpp
  src/run_length_section.cpp)
add_library(abcirl::report ALIAS abcirl_report_lib)
target_include_directories(abcirl_report_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(abcirl_report_lib
  PUBLIC abcirl::analysis abcirl::results abcirl::evaluation abcirl::controllers
  PRIVATE nlohmann_json::nlohmann_json abcirl_options)

add_executable(abcirl-report src/main.cpp)
target_link_libraries(abcirl-report PRIVATE abcirl_report_lib CLI11::CLI11 abcirl_options)

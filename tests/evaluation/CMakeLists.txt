# abcirl::evaluation: the per-step metrics, the forecasts' scores and baselines, degenerate
# runs, the per-run tables and the calibration of run posteriors.
abcirl_add_test(evaluation_tests
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/../likelihood/lmdp_samples.cpp baselines_test.cpp
          metrics_test.cpp run_analysis_test.cpp degenerate_test.cpp calibration_test.cpp
          scores_test.cpp
  LIBS abcirl::evaluation abcirl::likelihood abcirl::numerics)

# abcirl::evaluation: the per-step metrics, the out-of-sample scores, degenerate runs, the
# per-run tables and the calibration of run posteriors.
abcirl_add_test(evaluation_tests
  SOURCES metrics_test.cpp run_analysis_test.cpp degenerate_test.cpp calibration_test.cpp
          scores_test.cpp
  LIBS abcirl::evaluation abcirl::numerics)

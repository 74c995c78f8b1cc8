abcirl_add_test(analysis_tests
  SOURCES metrics_test.cpp recovery_test.cpp run_analysis_test.cpp degenerate_test.cpp
          calibration_test.cpp scores_test.cpp
  LIBS abcirl::analysis abcirl::numerics)

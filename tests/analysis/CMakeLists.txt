abcirl_add_test(analysis_tests
  SOURCES metrics_test.cpp recovery_test.cpp run_analysis_test.cpp degenerate_test.cpp
          calibration_test.cpp scores_test.cpp result_groups_test.cpp
          pooled_distributions_test.cpp method_comparison_test.cpp claims_test.cpp
          grid_extent_test.cpp grid_sensitivity_test.cpp statistics_test.cpp
          bandwidth_sweep_test.cpp estimate_errors_test.cpp behaviour_test.cpp
  LIBS abcirl::analysis abcirl::numerics)

# abcirl::analysis: the study's aggregates, comparisons, bootstrap intervals and claims, on
# small hand-made result sets.
abcirl_add_test(analysis_tests
  SOURCES bootstrap_test.cpp recovery_test.cpp result_groups_test.cpp
          pooled_distributions_test.cpp method_comparison_test.cpp claims_test.cpp
          grid_extent_test.cpp grid_sensitivity_test.cpp bandwidth_sweep_test.cpp
          estimate_errors_test.cpp
  LIBS abcirl::analysis abcirl::numerics)

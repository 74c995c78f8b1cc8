# abcirl::analysis: the study's side of the results. Everything computed from the result
# tables read back (abcirl::results): aggregates over runs, comparisons of methods with
# bootstrap intervals, the bandwidth and grid studies, and the study's claims judged on them.
# The report (reports/) words what it returns; nothing in libs/ uses it.
abcirl_add_library(analysis
  SOURCES src/bandwidth_sweep.cpp src/bootstrap.cpp src/claim_rules.cpp
          src/claims_likelihood.cpp src/claims_posteriors.cpp src/claims_primary_share.cpp
          src/claims_r2.cpp src/estimate_errors.cpp src/grid_extent.cpp
          src/grid_sensitivity.cpp src/method_comparison.cpp
          src/pooled_distributions.cpp src/recovery.cpp src/result_groups.cpp
          src/closed_loop_summary.cpp src/identifiability.cpp src/run_length.cpp
  PUBLIC abcirl::results abcirl::numerics)

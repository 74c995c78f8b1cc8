# abcirl::analysis: the study's metrics (docs/model.md 5), the per-run result tables
# (docs/formats.md), and everything computed from those tables read back: aggregates over
# runs, comparisons of methods, the bandwidth and grid studies, and the study's claims judged
# on them. Sits above abc and numerics; experiments/ and reports/ use it.
abcirl_add_library(analysis
  SOURCES src/bandwidth_sweep.cpp src/calibration.cpp src/claim_rules.cpp
          src/claims_likelihood.cpp src/claims_posteriors.cpp src/claims_primary_share.cpp
          src/claims_r2.cpp src/estimate_errors.cpp src/grid_extent.cpp
          src/grid_sensitivity.cpp src/held_out.cpp src/method_comparison.cpp
          src/method_labels.cpp src/metrics.cpp src/pooled_distributions.cpp src/recovery.cpp
          src/result_groups.cpp src/run_analysis.cpp src/scores.cpp src/statistics.cpp
          src/tables.cpp src/closed_loop_summary.cpp src/identifiability.cpp src/run_length.cpp
  PUBLIC abcirl::abc
  PRIVATE abcirl::numerics)

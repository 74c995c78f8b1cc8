# abcirl::evaluation: what a run's methods are judged by (docs/model.md 5): the per-step
# metrics, the forecasts' scores and the baselines they are compared with, the held-out fits
# and the calibration of run posteriors, gathered for every method of a run and turned into the
# rows of abcirl::results. The LMDP policy (libs/likelihood) serves the forecasts of a plugged-in
# or held-out theta.
abcirl_add_library(evaluation
  SOURCES src/baselines.cpp src/calibration.cpp src/held_out.cpp src/held_out_splits.cpp src/metrics.cpp
          src/oracle_plug_in.cpp src/run_analysis.cpp src/scores.cpp src/tables.cpp
  PUBLIC abcirl::abc abcirl::likelihood abcirl::results
  PRIVATE abcirl::numerics Threads::Threads)

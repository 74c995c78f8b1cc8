# abcirl::evaluation: what a run's methods are judged by (docs/model.md 5): the per-step
# metrics, the out-of-sample scores, the held-out fits and the calibration of run posteriors,
# gathered for every method of a run and turned into the rows of abcirl::results.
abcirl_add_library(evaluation
  SOURCES src/calibration.cpp src/held_out.cpp src/metrics.cpp src/run_analysis.cpp
          src/scores.cpp src/tables.cpp
  PUBLIC abcirl::abc abcirl::results
  PRIVATE abcirl::numerics)

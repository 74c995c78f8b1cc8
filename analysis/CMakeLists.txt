# abcirl::analysis: the study's metrics (docs/model.md 5) and the per-run result tables
# (docs/formats.md). Sits above abc and likelihood; experiments/ and reports/ use it.
abcirl_add_library(analysis
  SOURCES src/calibration.cpp src/held_out.cpp src/metrics.cpp src/recovery.cpp
          src/run_analysis.cpp src/scores.cpp src/statistics.cpp
          src/tables.cpp
  PUBLIC abcirl::abc
  PRIVATE abcirl::numerics)

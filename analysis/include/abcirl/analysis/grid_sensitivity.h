#pragma once

#include <optional>
#include <string>
#include <vector>

#include <abcirl/results/records.h>

namespace abcirl {

/// The grid methods of one of the study's experiments on its own grid against a finer grid on
/// the same runs (report section 8, "Grid sensitivity"): what claims 1 and 5 rest on, on each
/// grid. R-squared is the study's measure (predictive-mode) on `subset`, over `sets` only.
struct GridSensitivity {
  std::string subset;                ///< the secondary's steps where there is one, else primary
  std::vector<long long> sets;       ///< obstacle sets of the fine-grid rows, in table order
  std::vector<std::string> methods;  ///< methods of the fine-grid rows, in table order
  /// Median R-squared of one method and AI on each grid.
  struct Medians {
    std::string method;
    int ai = 0;
    std::optional<double> study, fine;
  };
  std::vector<Medians> medians;  ///< every method, then every AI of the study's experiment
  /// Methods with AI 2's median on both grids and at least two AIs on the study's: in how many
  /// of them AI 2's median is the lowest (ties count), on each grid.
  int compared = 0, ai2_lowest_study = 0, ai2_lowest_fine = 0;
  /// Median over AIs and methods of those medians; set only when both grids have some.
  std::optional<double> median_study, median_fine;
  /// Median of AI 2's pooled alpha (estimates.csv, all steps): the study's grid methods' over
  /// `sets`, and every fine-grid row's.
  std::optional<double> ai2_alpha_study, ai2_alpha_fine;
};

/// Compares `study` (the study's experiment) with the rows of the fine-grid run of its
/// configuration, `fine_r2` (its r2.csv) and `fine_estimates` (its estimates.csv).
GridSensitivity compare_grids(const ExperimentResults& study, const std::vector<R2Record>& fine_r2,
                              const std::vector<EstimateRecord>& fine_estimates);

}  // namespace abcirl

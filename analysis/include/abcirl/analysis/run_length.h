#pragma once

#include <optional>
#include <string>
#include <vector>

#include <abcirl/results/records.h>

namespace abcirl {

/// The central 90% interval widths of one run-level posterior's marginals (one row of
/// calibration.csv: width90_sigma, width90_alpha), empty where the row has none.
struct IntervalWidths {
  std::string method;
  std::optional<double> sigma, alpha;
};

/// One experiment's results at one run length N: its tables and its calibration.csv widths.
struct RunLengthInput {
  int n = 0;
  const ExperimentResults* experiment = nullptr;
  std::vector<IntervalWidths> widths;
};

/// One method at one N, over the runs (subset all; medians over runs).
struct RunLengthPoint {
  int n = 0;
  int runs = 0;
  /// |(sigma, alpha) estimate - truth| (Euclidean), over the runs with an estimate (for `mle`,
  /// those whose sigma is identified).
  std::optional<double> error;
  /// Widths of the central 90% interval of each marginal of the run-level posterior
  /// (calibration.csv).
  std::optional<double> width_sigma, width_alpha;
  std::optional<double> log_score;           ///< scores.csv, out of sample
  std::optional<double> held_out_log_score;  ///< held_out.csv
};

/// A method's error against N: the points in increasing N, and the log-log slope of the
/// error between each pair of neighbouring N (empty where either error is missing or 0).
struct RunLengthCurve {
  std::string method;
  std::vector<RunLengthPoint> points;
  std::vector<std::optional<double>> slopes;  ///< points.size() - 1 of them
  /// The smallest N from which the error falls at less than half the N^-1/2 rate (slope above
  /// -0.25) up to the largest N; empty when it keeps falling that fast.
  std::optional<int> flattens_from;
};

/// Slope above which an error curve counts as flat: half the N^-1/2 rate of a consistent
/// estimator under a well-specified model.
inline constexpr double kFlatSlope = -0.25;

/// The curves of every method of the inputs' first experiment (`mle` among them), in its
/// order; the inputs in any order of N. Methods of calibration.csv only (`mle-robust`) are
/// left out.
std::vector<RunLengthCurve> run_length_curves(const std::vector<RunLengthInput>& inputs);

}  // namespace abcirl

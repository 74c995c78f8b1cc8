#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/results/naming.h>
#include <abcirl/world/simulation.h>

namespace abcirl {

/// The leading columns of every result row (docs/formats.md, "Common columns").
struct RunLabel {
  std::string experiment;
  std::string ai;   ///< "1".."4", or "n/a" for an imported trajectory
  std::string set;  ///< obstacle set seed, or "n/a"
};

/// Ground truth of a run, when known (simulated runs).
struct RunTruth {
  FieldParameters primary{};
  std::optional<FieldParameters> secondary;
};

/// A pooled estimate row of estimates.csv that is not a grid cell (the pooled MLE).
struct EstimateRow {
  std::string method;
  Subset subset = Subset::kAll;
  int n_steps = 0;
  Measured sigma, alpha, beta, se_sigma, se_alpha, se_log_beta;
  /// Robust (sandwich) standard errors, beside the observed-information ones above.
  Measured robust_se_sigma, robust_se_alpha, robust_se_log_beta;
  /// Dependence-robust standard errors (HAC, Newey-West at hac_bandwidth steps; moving-block
  /// bootstrap) and the 95% profile-likelihood interval of sigma (docs/model.md 6).
  Measured hac_se_sigma = Measured::missing("no long-run covariance");
  Measured hac_se_alpha = Measured::missing("no long-run covariance");
  Measured hac_se_log_beta = Measured::missing("no long-run covariance");
  Measured hac_bandwidth = Measured::missing("no long-run covariance");
  Measured bootstrap_se_sigma = Measured::missing("no block bootstrap");
  Measured bootstrap_se_alpha = Measured::missing("no block bootstrap");
  Measured bootstrap_se_log_beta = Measured::missing("no block bootstrap");
  Measured profile_lower_sigma = Measured::missing("no profile interval");
  Measured profile_upper_sigma = Measured::missing("no profile interval");
  /// Correlation of sigma and alpha from the observed information (the Wald posterior's).
  Measured corr_sigma_alpha = Measured::missing("no observed information");
  Measured nll;
  /// nll minus the least value of the fit's full-data profile scan (<= 0: no scanned sigma
  /// beats the optimum).
  Measured profile_gap;
  std::string sigma_identified = "n/a";  ///< "yes", "no" or "n/a"
  std::string status;
  long long evaluations = 0;
  std::string note;
};

/// A wall-clock cost row of timings.csv.
struct TimingRow {
  std::string method;
  std::string phase;
  double seconds = 0.0;
  long long evaluations = 0;
};

// Each writer puts its header line first when `header` is true; docs/formats.md describes
// every column.
void write_runs_table(std::ostream& out, const RunLabel& label,
                      const std::optional<RunTruth>& truth, const RunSummary& summary, bool header);
void write_r2_table(std::ostream& out, const RunLabel& label,
                    const std::vector<MethodResults>& methods, bool header);
void write_epsilon_table(std::ostream& out, const RunLabel& label,
                         const std::vector<MethodResults>& methods, bool header);
void write_entropy_table(std::ostream& out, const RunLabel& label,
                         const std::vector<MethodResults>& methods, bool header);
/// ABC-style pooled cells from `methods`, then `extra` rows (the pooled MLE).
void write_estimates_table(std::ostream& out, const RunLabel& label,
                           const std::optional<RunTruth>& truth,
                           const std::vector<MethodResults>& methods,
                           const std::vector<EstimateRow>& extra, bool header);
/// The forecasts' scores (scores.csv): every method's, then the baselines'.
void write_scores_table(std::ostream& out, const RunLabel& label,
                        const std::vector<MethodResults>& methods,
                        const std::vector<ForecastScores>& baselines, bool header);
/// The score columns shared by scores.csv and held_out.csv, and their cells (means over the
/// steps; the PIT histogram's counts).
std::string forecast_score_header();
void write_forecast_score_cells(std::ostream& out, const ForecastScoreSums& sums);
void write_snapshots_table(std::ostream& out, const RunLabel& label,
                           const std::vector<MethodResults>& methods, bool header);
void write_steps_table(std::ostream& out, const MethodResults& method);
void write_posteriors_table(std::ostream& out, const MethodResults& method);
/// The same tables a row at a time, for a writer that streams them as the steps are computed
/// (StepSink): the header, then one row per step.
void write_steps_header(std::ostream& out);
void write_step_row(std::ostream& out, const StepRecord& step);
/// `cells` columns p0 .. p<cells - 1>.
void write_posteriors_header(std::ostream& out, Eigen::Index cells);
void write_posterior_row(std::ostream& out, int t, const Eigen::VectorXd& probability);
void write_timings_table(std::ostream& out, const RunLabel& label,
                         const std::vector<TimingRow>& rows, bool header);

/// `value` as a table cell: shortest round-trip text, or "n/a".
std::string cell(const Measured& value);

}  // namespace abcirl

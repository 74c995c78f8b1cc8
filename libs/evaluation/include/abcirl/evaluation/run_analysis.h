#pragma once

#include <array>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <abcirl/abc/inference.h>
#include <abcirl/evaluation/metrics.h>
#include <abcirl/evaluation/scores.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// Which steps a metric covers (docs/model.md 5): all, or those of one controller.
enum class Subset : int { kAll = 0, kPrimary = 1, kSecondary = 2 };
inline constexpr std::array<Subset, 3> kSubsets = {Subset::kAll, Subset::kPrimary,
                                                   Subset::kSecondary};
std::string_view to_string(Subset subset);
bool contains(Subset subset, ControllerRole role);

/// The three predictors of docs/model.md 5.
enum class Predictor : int { kMap = 0, kPredictiveMode = 1, kOneStepAhead = 2 };
inline constexpr std::array<Predictor, 3> kPredictors = {
    Predictor::kMap, Predictor::kPredictiveMode, Predictor::kOneStepAhead};
std::string_view to_string(Predictor predictor);

/// Number of 0.1-bit entropy histogram bins (0 .. 7.2 bits).
inline constexpr int kEntropyBins = 72;

/// One method's results at one step (docs/formats.md, steps/<method>.csv).
struct StepRecord {
  int t = 0;
  ControllerRole controller = ControllerRole::kPrimary;
  int observed_heading = 0;
  int map_particle = 0;
  FieldParameters map{};
  int map_heading = 0;
  int predictive_mode_heading = 0;
  int one_step_ahead_heading = 0;  ///< 0 at the first step
  double entropy = 0.0;
  double p_eps0 = 0.0;
  double p_eps_le2 = 0.0;
  double mean_eps = 0.0;
  double p_eps_gt90 = 0.0;
  /// Out of sample (docs/formats.md, scores.csv): the mode of the predictive over step t's
  /// headings from step t - 1's posterior, and the smoothed log score of the observed heading
  /// under it; 0 and NaN at the first step.
  int predictive_heading = 0;
  double predictive_log_score = std::numeric_limits<double>::quiet_NaN();
  /// In sample, for contrast: the same score under step t's own posterior.
  double in_sample_log_score = 0.0;
};

/// A pooled point estimate from per-step posteriors: the support cell maximising the sum of
/// per-step log posteriors over a subset.
struct PooledCell {
  int cell = 0;
  FieldParameters theta{};
};

/// One method's per-run metrics over one subset of steps.
struct SubsetMetrics {
  int n_steps = 0;
  std::array<Measured, 3> r2;            ///< by Predictor, on step vectors
  std::array<Measured, 3> r2_positions;  ///< by Predictor, on absolute positions
  std::array<int, 3> predictor_steps{};  ///< steps each predictor covers
  EpsilonDistribution epsilon{};         ///< mean of P_t over the subset's steps
  double entropy_mean = 0.0;
  double entropy_median = 0.0;
  double near_max_share = 0.0;  ///< share within 0.01 bit of log2(support size)
  std::array<int, kEntropyBins> entropy_histogram{};
  std::optional<PooledCell> pooled;
  /// The product pooling of the per-step posteriors over the subset, normalised: log p(i) =
  /// sum_t log p_t(i) - const (its argmax is `pooled`); empty when not on a fixed support.
  Eigen::VectorXd pooled_log_posterior;
  ScoreSums predictive;              ///< out of sample, steps after the first (scores.csv)
  double in_sample_log_score = 0.0;  ///< sum over the same steps
};

/// Scores of a reference predictor that needs no posterior (scores.csv): `uniform-prior`, the
/// flat posterior's predictive, and `true-theta`, the RL controller at the run's true
/// parameters (it measures how far the APF controller that made the data is from the one-step
/// LMDP controller every method fits; a fitted theta can come closer).
struct BaselineScores {
  std::string name;
  std::array<ScoreSums, 3> subsets;  ///< by Subset, steps after the first
};

/// A method's complete results for one run.
struct MethodResults {
  std::string method;
  std::vector<StepRecord> steps;
  std::array<SubsetMetrics, 3> subsets;  ///< by Subset
  /// Full posteriors (probabilities) at the snapshot steps, keyed by t.
  std::vector<std::pair<int, Eigen::VectorXd>> snapshots;
  /// Every step's full posterior, only when requested (they are large).
  std::vector<Eigen::VectorXd> posteriors;
  const std::vector<FieldParameters>* particles = nullptr;  ///< of the last step
};

/// Options of RunAnalysis.
struct AnalysisOptions {
  std::set<int> snapshot_steps;  ///< t of the steps whose full posterior is kept
  bool keep_posteriors = false;  ///< keep every step's full posterior
  /// The run's true parameters, when known: enable the `true-theta` baseline. The secondary's
  /// steps are scored with `true_secondary` (or not at all without it).
  std::optional<FieldParameters> true_primary;
  std::optional<FieldParameters> true_secondary;
};

/// A PosteriorSink that computes the study's metrics (docs/model.md 5) for every method of a run.
class RunAnalysis : public PosteriorSink {
 public:
  RunAnalysis(const Trajectory& trajectory, std::vector<std::string> methods,
              AnalysisOptions options = {});

  /// Scores the baselines of the step (from the second step on).
  void begin_step(const StepEvidence& evidence) override;
  void consume(std::size_t method, const StepEvidence& evidence, const StepPosterior& posterior,
               int one_step_ahead_heading) override;

  /// Computes the per-subset metrics once every step has been consumed.
  std::vector<MethodResults> finish();
  /// The baselines' scores (complete after the last step).
  const std::vector<BaselineScores>& baselines() const { return baselines_; }

 private:
  struct Accumulator {
    MethodResults results;
    std::array<EpsilonDistribution, 3> epsilon_sum{};
    std::array<Eigen::VectorXd, 3> log_posterior_sum;
    bool all_on_support = true;
    // The previous step's posterior: its predictive over this step's headings is the method's
    // out-of-sample forecast.
    Eigen::VectorXd previous_probability;
    const std::vector<FieldParameters>* previous_particles = nullptr;
    bool previous_on_support = true;
    std::vector<FieldParameters> previous_own_particles;  ///< copied when off the support
  };

  const Trajectory& trajectory_;
  AnalysisOptions options_;
  std::vector<Accumulator> accumulators_;
  std::vector<BaselineScores> baselines_;
};

}  // namespace abcirl

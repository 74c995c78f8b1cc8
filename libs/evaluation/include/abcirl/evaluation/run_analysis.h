#pragma once

#include <array>
#include <cstdint>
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
  /// The method's forecast of step t, made before the step (docs/model.md 5, scores.csv): its
  /// mode, and its log score and circular CRPS at the observed heading.
  StepScore forecast;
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
  ForecastScores forecasts;                                 ///< its forecasts' scores (scores.csv)
};

/// Receives each method's record and posterior of every step as RunAnalysis computes them:
/// the per-step tables are streamed to their files this way instead of being kept, so that a
/// run's memory does not grow with its length by what those tables hold (docs/performance.md,
/// "Memory").
class StepSink {
 public:
  virtual ~StepSink() = default;
  /// `probability` is the step's posterior over `particles` (exp of its log probability).
  virtual void step(std::size_t method, const StepRecord& record,
                    const Eigen::VectorXd& probability) = 0;
};

/// Options of RunAnalysis.
struct AnalysisOptions {
  std::set<int> snapshot_steps;  ///< t of the steps whose full posterior is kept
  bool keep_posteriors = false;  ///< keep every step's full posterior
  /// Keep every StepRecord in MethodResults::steps (for callers that read them in memory);
  /// false keeps only the 16 bytes a step that the run's metrics need (its entropy, for the
  /// median, and the predicted headings, for R-squared).
  bool keep_steps = true;
  StepSink* step_sink = nullptr;  ///< receives every step as it is computed
  /// The run's true parameters, when known: enable the `oracle-plug-in` and `true-controller`
  /// baselines (docs/model.md 5); the secondary's steps use `true_secondary` (the primary's
  /// without it).
  std::optional<FieldParameters> true_primary;
  std::optional<FieldParameters> true_secondary;
  /// How the oracle's fields are evaluated (the experiment's field evaluation).
  FieldEvaluation field_evaluation = FieldEvaluation::kFast;
};

/// A PosteriorSink that computes the study's metrics (docs/model.md 5) for every method of a run,
/// scores every method's forecasts and those of the baselines (`uniform-heading`,
/// `prior-predictive`, and with a known truth `oracle-plug-in` and `true-controller`).
class RunAnalysis : public PosteriorSink {
 public:
  RunAnalysis(const Trajectory& trajectory, std::vector<std::string> methods,
              AnalysisOptions options = {});
  ~RunAnalysis() override;

  /// Scores the baselines' forecasts of the step, then shows them the step.
  void begin_step(const StepEvidence& evidence) override;
  void consume_forecast(std::size_t method, const ForecastEvidence& evidence,
                        const HeadingForecast& forecast) override;
  void consume(std::size_t method, const StepEvidence& evidence, const StepPosterior& posterior,
               int one_step_ahead_heading) override;

  /// Computes the per-subset metrics once every step has been consumed.
  std::vector<MethodResults> finish();
  /// The baselines' scores (after finish()).
  const std::vector<ForecastScores>& baselines() const { return baseline_scores_; }

 private:
  // What finish() needs of a step besides the trajectory: the entropy (for the median) and
  // the heading each predictor chose (for R-squared, docs/model.md 5).
  struct StepSummary {
    double entropy = 0.0;
    std::array<std::int16_t, 3> headings{};  ///< by Predictor; 0: none
    ControllerRole controller = ControllerRole::kPrimary;
  };
  struct Accumulator {
    MethodResults results;
    std::vector<StepSummary> summaries;
    std::array<EpsilonDistribution, 3> epsilon_sum{};
    std::array<Eigen::VectorXd, 3> log_posterior_sum;
    bool all_on_support = true;
    ForecastScorer scorer;
    StepScore forecast;  ///< this step's, until its posterior arrives
  };
  struct Baseline;

  const Trajectory& trajectory_;
  AnalysisOptions options_;
  std::vector<Accumulator> accumulators_;
  std::vector<Baseline> baselines_;
  std::vector<ForecastScores> baseline_scores_;
};

}  // namespace abcirl

#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <abcirl/abc/prior.h>
#include <abcirl/abc/scheme.h>

namespace abcirl {

/// Receives every method's posterior at every step, in step order.
class PosteriorSink {
 public:
  virtual ~PosteriorSink() = default;
  /// Called once per step, before any method's posterior of that step, with the shared
  /// evidence (for scores that need no posterior, such as baselines). Does nothing by default.
  virtual void begin_step(const StepEvidence& evidence) { (void)evidence; }
  /// `one_step_ahead_heading` is the heading that step index - 1's MAP particle predicts for
  /// this step (docs/model.md 5, one-step-ahead), or 0 at the first step.
  virtual void consume(std::size_t method, const StepEvidence& evidence,
                       const StepPosterior& posterior, int one_step_ahead_heading) = 0;
  /// Called for every method at every step before its posterior of that step, with its
  /// forecast of the step (Scheme::forecast), valid during the call only. Does nothing by
  /// default.
  virtual void consume_forecast(std::size_t method, const ForecastEvidence& evidence,
                                const HeadingForecast& forecast) {
    (void)method;
    (void)evidence;
    (void)forecast;
  }
};

/// Sees every step's shared evidence once, in step order, before the schemes do: for per-run
/// analyses that need the evidence but give no posterior (the switching fit, docs/switching.md).
class EvidenceObserver {
 public:
  virtual ~EvidenceObserver() = default;
  virtual void observe(const StepEvidence& evidence) = 0;
};

/// Cost of one run of inference.
struct InferenceCost {
  long long field_terms = 0;  ///< Gaussian terms evaluated for the shared evidence
  double evidence_seconds = 0.0;
  std::vector<double> scheme_seconds;    ///< per method: begin_run, every step and end_run
  std::vector<double> forecast_seconds;  ///< per method: every forecast
  double observer_seconds = 0.0;         ///< the EvidenceObserver's observe() calls
};

/// A scheme broke the contract of Scheme::step (a bug in the scheme, exit 1).
class SchemeContractError : public std::logic_error {
 public:
  explicit SchemeContractError(const std::string& message) : std::logic_error(message) {}
};

/// Throws SchemeContractError naming the scheme class, the step and the fault unless `posterior` is
/// what Scheme::step must return: particles set and non-empty (the prior's support when
/// on_support), one log probability and one heading per particle, probabilities that sum to 1
/// (checked at step 0 and every 64th step).
void check_step_posterior(const Scheme& scheme, const StepPosterior& posterior, const Prior& prior,
                          int step);

/// Throws SchemeContractError unless `forecast` is a distribution: probabilities in [0, 1]
/// summing to 1 (to 1e-9).
void check_forecast(const Scheme& scheme, const HeadingForecast& forecast, int step);

/// Runs every scheme over `trajectory` in one pass: each step's evidence (the fields and the RL
/// choice of every support cell) is computed once and shared by all schemes, which get
/// begin_run before the first step and end_run after the last. At each step every scheme first
/// forecasts the step from its pre-observation part (Scheme::forecast, passed to
/// PosteriorSink::consume_forecast), then takes the whole evidence (Scheme::step). Each method
/// has its own StepPosterior, checked after every step (check_step_posterior()); forecasts are
/// checked as often as the posterior's normalisation (check_forecast()). Polls for an
/// interrupt between steps (core/interrupt.h). `continuous_prior` is passed to the schemes
/// (RunContext::continuous_prior); nullptr lets samplers use the grid's hull. `observer`, when
/// given, sees every step's evidence too.
InferenceCost run_inference(const Trajectory& trajectory, const Prior& prior,
                            std::vector<std::unique_ptr<Scheme>>& schemes,
                            FieldEvaluation field_evaluation, PosteriorSink& sink,
                            const Prior* continuous_prior = nullptr,
                            EvidenceObserver* observer = nullptr);

/// Index of the largest entry (ties: the lowest index).
int argmax(const Eigen::VectorXd& values);

}  // namespace abcirl

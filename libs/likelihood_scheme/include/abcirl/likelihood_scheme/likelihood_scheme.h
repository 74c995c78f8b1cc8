#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <abcirl/abc/scheme.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/likelihood/run_fits.h>
#include <abcirl/likelihood/scan_data.h>

namespace abcirl {

/// The per-step likelihood posterior of docs/model.md 6 as a scheme ("likelihood"). It fits the
/// run once (the fits of fit_run(): every step, each controller's steps, and the prefixes of
/// the look-ahead-free beta), reusing the shared evidence's fields: each step's fields at the
/// scan sigmas the evidence holds go into a single-precision FieldBank, the prefix before
/// checkpoint T_k is fitted when step T_k arrives, and the subsets' fits run in end_run. A run
/// longer than kMaxBankedSteps is fitted in begin_run on fields of its own (the bank would take
/// about 21.6 KB a step); the results are the same bits either way. Then at step t, on the
/// prior's support (uniform prior),
///
///   log p_t(i) = log pi_{theta_i}(b_t | x_t) + const
///              = -beta v_i(b_t) - logsumexp_b(-beta v_i(b)) + const,
///
/// v_i = alpha_i r_{sigma_i} + (1 - alpha_i) g, normalised over the cells with log-sum-exp, at
/// the beta fitted on the steps before the last checkpoint T_k <= t (RunFits::beta_before), so
/// the temperature has not seen the step it scores, nor any later one. Before the first
/// checkpoint no beta has been fitted and the posterior is the uniform prior. It uses the
/// shared evidence's fields and per-cell values, so it costs no field evaluation per step; the
/// fits evaluate fields only at sigmas the evidence lacks. Needs a discrete prior and steps in
/// order (as run_inference gives them).
///
/// Its forecast of step t (docs/model.md 5) is the posterior mixture of the cells' policies,
/// q_t(h) = sum_i p_{t-1,i} pi_{theta_i, beta}(b_h | x_t), at the beta of step t; before the first
/// checkpoint, where no beta exists, the uniform heading distribution. Cells below 2^-64 of the
/// most probable one, and states below 2^-60 of a policy's largest, are left out of the linear
/// mixture (together under 2^-55 of the mass); a heading whose forecast probability is below
/// 2^-20 takes its log from the exact sum over every cell in log space, so the log score is
/// exact in the tails too.
inline constexpr int kMaxBankedSteps = 4000;

class LikelihoodScheme : public Scheme {
 public:
  explicit LikelihoodScheme(RunFitOptions options = {});
  /// Prepares the run's fits (with the simulator's field evaluation mode); fits a run longer
  /// than kMaxBankedSteps at once. Throws std::invalid_argument without a discrete prior and
  /// NumericalError when a fit fails.
  void begin_run(const RunContext& context) override;
  /// Banks the step's fields and fits the prefix of a checkpoint that this step reaches, then
  /// forms the posterior. std::logic_error for a step out of order while banking.
  void step(const StepEvidence& evidence, StepPosterior& posterior) override;
  /// Fits the subsets from the bank and releases it.
  void end_run() override;
  bool uses_cell_values() const override { return true; }
  void forecast(const ForecastEvidence& evidence, HeadingForecast& out) const override;
  /// pooled_sigma, pooled_alpha, pooled_beta, pooled_nll ("n/a" when not finite) and
  /// pooled_status of the all-steps fit, and the checkpoints' betas.
  std::vector<std::pair<std::string, std::string>> run_facts() const override;

  /// The fits of the current run (after end_run), so callers need not refit.
  const RunFits& fits() const { return fits_; }

  /// Whether end_run fits the subsets (all steps, each controller's; true by default). Without
  /// them the per-step posterior and forecasts are the same bits (they use the prefix fits
  /// only), and fits().all, .primary and .secondary are n/a with status "not-fitted": for a
  /// caller that wants no pooled estimates, the subsets' certified fits cost most of the
  /// scheme's work (docs/performance.md).
  void set_fit_subsets(bool fit) { fit_subsets_ = fit; }

 private:
  /// The cells' policies at one step and beta: their normalisers, computed as they are needed,
  /// and the exact log mass of the forecast's mixture at one heading (its tail). With the
  /// evidence's per-cell values (ForecastEvidence::cell_values) each policy is formed from them,
  /// as the step's log likelihood is (cell_log_likelihoods), so that the step reuses the
  /// normalisers the forecast formed (log_sums()); without them, from the fields.
  class PolicyMixture : public ForecastTail {
   public:
    void reset(const ForecastEvidence& evidence, double beta,
               const std::vector<FieldParameters>& support, const Eigen::VectorXd& log_probability);
    /// log pi_i(b_h | x) of cell i.
    double log_policy(std::size_t cell, int heading) const;
    /// Adds p_i pi_i to `masses` and records cell i's normaliser.
    void add_cell(std::size_t cell, double probability, std::array<double, kHeadingCount>& masses);
    double log_mass(int heading) const override;
    /// The normalisers lmdp_log_sum_of_values() of the cells' values at step `index` and
    /// `beta`, NaN for a cell not yet formed; nullptr unless the mixture is of that step and
    /// beta and formed from values.
    const std::vector<double>* log_sums(int index, double beta) const;

   private:
    const LmdpNormaliser& normaliser(std::size_t cell) const;
    double log_sum(std::size_t cell) const;
    const double* values(std::size_t cell) const {
      return cell_values_->col(static_cast<Eigen::Index>(cell)).data();
    }
    double lowest(std::size_t cell) const { return values(cell)[(*headings_)[cell] - 1]; }
    int index_ = -1;
    double beta_ = 0.0;
    const BoundaryFields* fields_ = nullptr;
    const std::vector<int>* sigma_column_ = nullptr;
    const std::vector<int>* headings_ = nullptr;
    const Eigen::MatrixXd* cell_values_ = nullptr;  ///< null: policies from the fields
    const std::vector<FieldParameters>* support_ = nullptr;
    Eigen::VectorXd log_probability_;  ///< the mixture's weights: the previous posterior
    mutable std::vector<LmdpNormaliser> normalisers_;
    mutable std::vector<char> known_;
    mutable std::vector<double> log_sums_;  ///< from the values; NaN where not formed
  };

  RunFitOptions options_;
  RunFitOptions run_options_;  ///< options_ with the run's field evaluation
  bool fit_subsets_ = true;
  RunFits fits_;
  const std::vector<FieldParameters>* support_ = nullptr;
  const Trajectory* trajectory_ = nullptr;
  std::optional<FieldBank> bank_;         ///< while the run's steps arrive
  std::vector<int> bank_columns_;         ///< evidence column of each bank sigma
  Eigen::VectorXd last_log_probability_;  ///< the posterior of the last step
  mutable PolicyMixture mixture_;
};

/// log pi_theta(b_h | x) at inverse temperature `beta` for every cell of the evidence's support
/// at its observed heading: the unnormalised log posterior of LikelihoodScheme, from the
/// evidence's per-cell values and RL headings (lmdp_log_probability_of_values), or from its
/// fields when it kept no values. `log_likelihood` is resized.
/// `log_sums`, when given, holds each cell's normaliser lmdp_log_sum_of_values() at this step
/// and beta (NaN where unknown), as the forecast of the step formed them; the result is the
/// same bits.
void cell_log_likelihoods(const StepEvidence& evidence, double beta,
                          Eigen::VectorXd& log_likelihood,
                          const std::vector<double>* log_sums = nullptr);

/// The fits of the run that the "likelihood" scheme among `schemes` made (after its end_run),
/// or nullptr when none of them is that scheme: the pooled MLE and the calibration's Wald rows
/// reuse them instead of fitting the run again. Callers hold schemes through the Scheme
/// interface only; this library alone knows the concrete type.
const RunFits* likelihood_run_fits(const std::vector<std::unique_ptr<Scheme>>& schemes);

/// set_fit_subsets(false) on every "likelihood" scheme among `schemes`: for a run that reports
/// no pooled estimates (a config's `pooled_mle` false, `abcirl infer --no-mle`).
void skip_likelihood_subset_fits(std::vector<std::unique_ptr<Scheme>>& schemes);

/// Registers the "likelihood" scheme with SchemeRegistry (after the built-in methods of
/// register_builtin_methods(), which it calls first, so the default method list keeps its
/// order). Idempotent and thread-safe.
void register_likelihood_methods();

}  // namespace abcirl

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {

void cell_log_likelihoods(const StepEvidence& evidence, double beta,
                          Eigen::VectorXd& log_likelihood) {
  const std::vector<FieldParameters>& support = evidence.simulator->support();
  const int heading = evidence.transition->heading;
  const auto cells = static_cast<Eigen::Index>(support.size());
  log_likelihood.resize(cells);
  const bool kept = evidence.cell_values.cols() == cells;
  Eigen::VectorXd values(kHeadingCount);
  for (Eigen::Index i = 0; i < cells; ++i) {
    const auto cell = static_cast<std::size_t>(i);
    const double* column = nullptr;
    if (kept) {
      column = evidence.cell_values.col(i).data();
    } else {
      // The RL choice's values, rounded as rl_heading rounds them.
      const double alpha = support[cell].alpha;
      values = alpha * evidence.fields.repulsive.col(evidence.sigma_column[cell]).array() +
               (1.0 - alpha) * evidence.fields.attractive.array();
      column = values.data();
    }
    const double lowest = column[evidence.headings[cell] - 1];
    log_likelihood(i) = lmdp_log_probability_of_values(column, lowest, beta, heading);
  }
}

LikelihoodScheme::LikelihoodScheme(RunFitOptions options) : options_(std::move(options)) {
  options_.likelihood.validate();
}

void LikelihoodScheme::begin_run(const RunContext& context) {
  support_ = &context.simulator.support();
  if (support_->empty()) {
    throw std::invalid_argument("the likelihood scheme needs a discrete prior");
  }
  trajectory_ = &context.trajectory;
  run_options_ = options_;
  run_options_.likelihood.field_evaluation = context.simulator.mode();
  bank_.reset();
  bank_columns_.clear();
  const int steps = context.trajectory.size();
  if (steps == 0 || steps > kMaxBankedSteps) {
    fits_ = fit_run(context.trajectory, run_options_);
    return;
  }
  fits_ = RunFits{};
  fits_.checkpoints = run_checkpoints(steps, run_options_);
  // The bank keeps the evidence's fields at the sigmas of the scan that the support has.
  const LikelihoodOptions& likelihood = run_options_.likelihood;
  const auto in = [](const std::vector<double>& list, double sigma) {
    return std::find(list.begin(), list.end(), sigma) != list.end();
  };
  std::vector<double> sigmas;
  for (const FieldParameters& cell : *support_) {
    const bool scanned =
        in(likelihood.profile_sigmas, cell.sigma) || in(likelihood.grid_fit_sigmas, cell.sigma);
    if (scanned && !in(sigmas, cell.sigma)) sigmas.push_back(cell.sigma);
  }
  bank_.emplace(std::move(sigmas));
}

void LikelihoodScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
  if (bank_) {
    if (evidence.index != bank_->size()) {
      throw std::logic_error("likelihood scheme: step " + std::to_string(evidence.index) +
                             " out of order (expected " + std::to_string(bank_->size()) + ")");
    }
    // The prefix of a checkpoint this step reaches: steps 0 .. index - 1, all banked.
    const std::size_t fitted = fits_.checkpoint_betas.size();
    if (fitted < fits_.checkpoints.size() && fits_.checkpoints[fitted] == evidence.index) {
      fits_.checkpoint_betas.push_back(
          checkpoint_beta(*trajectory_, evidence.index, run_options_, &*bank_));
    }
    if (bank_columns_.empty()) {
      // The evidence's column of each bank sigma (the same at every step).
      for (const double sigma : bank_->sigmas()) {
        std::size_t cell = 0;
        while ((*support_)[cell].sigma != sigma) ++cell;
        bank_columns_.push_back(evidence.sigma_column[cell]);
      }
    }
    bank_->add(evidence.transition->heading, evidence.fields, bank_columns_);
  }
  const double beta = fits_.beta_before(evidence.index);
  posterior.particles = support_;
  posterior.on_support = true;
  posterior.headings = evidence.headings;
  if (std::isnan(beta)) {
    // Nothing seen yet: the uniform prior.
    posterior.log_probability.setConstant(static_cast<Eigen::Index>(support_->size()),
                                          -std::log(static_cast<double>(support_->size())));
    return;
  }
  if (!std::isfinite(beta)) {
    throw NumericalError("likelihood scheme: no finite beta for step " +
                         std::to_string(evidence.index));
  }
  cell_log_likelihoods(evidence, beta, posterior.log_probability);
  normalise_log_weights(posterior.log_probability);  // uniform prior: posterior = likelihood
}

void LikelihoodScheme::end_run() {
  if (!bank_) return;
  if (bank_->size() != trajectory_->size()) {
    throw std::logic_error("likelihood scheme: the run ended after " +
                           std::to_string(bank_->size()) + " of its " +
                           std::to_string(trajectory_->size()) + " steps");
  }
  fit_subsets(*trajectory_, run_options_, &*bank_, fits_);
  bank_.reset();
}

std::vector<std::pair<std::string, std::string>> LikelihoodScheme::run_facts() const {
  const PooledFit& fit = fits_.all;
  std::vector<std::pair<std::string, std::string>> facts = {
      {"pooled_sigma", format_or_na(fit.sigma)},
      {"pooled_alpha", format_or_na(fit.alpha)},
      {"pooled_beta", format_or_na(fit.beta)},
      {"pooled_nll", format_or_na(fit.nll)},
      {"pooled_status", fit.status}};
  for (std::size_t k = 0; k < fits_.checkpoints.size(); ++k) {
    facts.emplace_back("beta_before_step_" + std::to_string(fits_.checkpoints[k]),
                       format_or_na(fits_.checkpoint_betas[k]));
  }
  return facts;
}

void register_likelihood_methods() {
  static std::once_flag once;
  std::call_once(once, [] {
    register_builtin_methods();
    SchemeRegistry::instance().add(
        "likelihood",
        "per-step LMDP likelihood posterior on the grid at a beta fitted on earlier steps "
        "(docs/model.md "
        "6)",
        "likelihood", /*uses_kernel=*/false,
        [](const Spec&, const std::string&) { return std::make_unique<LikelihoodScheme>(); });
  });
}

}  // namespace abcirl

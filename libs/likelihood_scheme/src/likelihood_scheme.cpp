#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {

void cell_log_likelihoods(const BoundaryFields& fields, const std::vector<int>& sigma_column,
                          const std::vector<FieldParameters>& support, double beta, int heading,
                          Eigen::VectorXd& log_likelihood) {
  if (sigma_column.size() != support.size()) {
    throw std::invalid_argument("cell_log_likelihoods: one sigma column per support cell");
  }
  log_likelihood.resize(static_cast<Eigen::Index>(support.size()));
  for (std::size_t i = 0; i < support.size(); ++i) {
    log_likelihood(static_cast<Eigen::Index>(i)) =
        lmdp_log_probability(fields.repulsive.col(sigma_column[i]), fields.attractive,
                             lmdp_weights(support[i].alpha, beta), heading);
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
  RunFitOptions options = options_;
  options.likelihood.field_evaluation = context.simulator.mode();
  fits_ = fit_run(context.trajectory, options);
}

void LikelihoodScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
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
  cell_log_likelihoods(evidence.fields, evidence.sigma_column, *support_, beta,
                       evidence.transition->heading, posterior.log_probability);
  normalise_log_weights(posterior.log_probability);  // uniform prior: posterior = likelihood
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

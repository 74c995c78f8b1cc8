#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <abcirl/abc/kernel.h>
#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/likelihood/likelihood_scheme.h>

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

LikelihoodScheme::LikelihoodScheme(LikelihoodOptions options) : options_(std::move(options)) {
  options_.validate();
}

void LikelihoodScheme::begin_run(const RunContext& context) {
  support_ = &context.simulator.support();
  if (support_->empty()) {
    throw std::invalid_argument("the likelihood scheme needs a discrete prior");
  }
  LikelihoodOptions options = options_;
  options.field_evaluation = context.simulator.mode();
  const std::vector<int> steps = all_steps(context.trajectory);
  fit_ = fit_pooled_mle(context.trajectory, steps, options);
}

void LikelihoodScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
  if (!std::isfinite(fit_.beta)) {
    throw NumericalError("likelihood scheme: no pooled beta for step " +
                         std::to_string(evidence.index) + " (" + fit_.note + ")");
  }
  cell_log_likelihoods(evidence.fields, evidence.sigma_column, *support_, fit_.beta,
                       evidence.transition->heading, posterior.log_probability);
  normalise_log_weights(posterior.log_probability);  // uniform prior: posterior = likelihood
  posterior.particles = support_;
  posterior.on_support = true;
  posterior.headings = evidence.headings;
}

std::vector<std::pair<std::string, std::string>> LikelihoodScheme::run_facts() const {
  return {{"pooled_sigma", format_or_na(fit_.sigma)},
          {"pooled_alpha", format_or_na(fit_.alpha)},
          {"pooled_beta", format_or_na(fit_.beta)},
          {"pooled_nll", format_or_na(fit_.nll)},
          {"pooled_status", fit_.status}};
}

void register_likelihood_methods() {
  static std::once_flag once;
  std::call_once(once, [] {
    register_builtin_methods();
    SchemeRegistry::instance().add(
        "likelihood",
        "per-step LMDP likelihood posterior on the grid at the pooled-MLE beta (SPEC.md 6)",
        "likelihood", /*uses_kernel=*/false,
        [](const Spec&, const std::string&) { return std::make_unique<LikelihoodScheme>(); });
  });
}

}  // namespace abcirl

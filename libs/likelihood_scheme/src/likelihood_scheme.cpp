#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

// The forecast's linear mixture leaves out cells below 2^-64 of the most probable one (all of
// them together under 140 * 2^-64 < 2^-56 of the mass) and each policy's states below 2^-60 of
// its largest (under 2^-60 of the mass a cell carries); a heading whose probability is below
// 2^-20 therefore takes its log from the exact sum (relative error otherwise under 2^-35).
constexpr double kNegligibleCell = 64.0 * 0.69314718055994531;
constexpr double kMixtureExactBelow = 0x1p-20;

}  // namespace

void LikelihoodScheme::PolicyMixture::reset(const ForecastEvidence& evidence, double beta,
                                            const std::vector<FieldParameters>& support,
                                            const Eigen::VectorXd& log_probability) {
  index_ = evidence.index;
  beta_ = beta;
  fields_ = evidence.fields;
  sigma_column_ = evidence.sigma_column;
  headings_ = evidence.headings;
  const auto cells = static_cast<Eigen::Index>(support.size());
  const bool values = evidence.cell_values != nullptr && evidence.cell_values->cols() == cells;
  cell_values_ = values ? evidence.cell_values : nullptr;
  support_ = &support;
  log_probability_ = log_probability;
  normalisers_.resize(support.size());
  known_.assign(support.size(), 0);
  log_sums_.assign(values ? support.size() : 0, std::numeric_limits<double>::quiet_NaN());
}

const LmdpNormaliser& LikelihoodScheme::PolicyMixture::normaliser(std::size_t cell) const {
  if (!known_[cell]) {
    normalisers_[cell] =
        lmdp_normaliser(fields_->repulsive.col((*sigma_column_)[cell]), fields_->attractive,
                        lmdp_weights((*support_)[cell].alpha, beta_));
    known_[cell] = 1;
  }
  return normalisers_[cell];
}

double LikelihoodScheme::PolicyMixture::log_sum(std::size_t cell) const {
  if (std::isnan(log_sums_[cell])) {
    log_sums_[cell] = lmdp_log_sum_of_values(values(cell), lowest(cell), beta_);
  }
  return log_sums_[cell];
}

double LikelihoodScheme::PolicyMixture::log_policy(std::size_t cell, int heading) const {
  if (cell_values_) {
    return lmdp_log_probability_of_values(values(cell), lowest(cell), beta_, heading,
                                          log_sum(cell));
  }
  const LmdpNormaliser& n = normaliser(cell);
  const auto b = static_cast<Eigen::Index>(heading - 1);
  const double exponent =
      lmdp_exponent(fields_->repulsive((b), (*sigma_column_)[cell]), fields_->attractive(b),
                    lmdp_weights((*support_)[cell].alpha, beta_));
  return (exponent - n.top) - n.log_sum;  // as lmdp_log_probability forms it
}

void LikelihoodScheme::PolicyMixture::add_cell(std::size_t cell, double probability,
                                               std::array<double, kHeadingCount>& masses) {
  if (cell_values_) {
    log_sums_[cell] =
        lmdp_add_policy_of_values(values(cell), lowest(cell), beta_, probability, masses.data());
    return;
  }
  normalisers_[cell] =
      lmdp_add_policy(fields_->repulsive.col((*sigma_column_)[cell]), fields_->attractive,
                      lmdp_weights((*support_)[cell].alpha, beta_), probability, masses.data());
  known_[cell] = 1;
}

const std::vector<double>* LikelihoodScheme::PolicyMixture::log_sums(int index, double beta) const {
  return cell_values_ && index == index_ && beta == beta_ ? &log_sums_ : nullptr;
}

double LikelihoodScheme::PolicyMixture::log_mass(int heading) const {
  Eigen::VectorXd terms(log_probability_.size());
  for (Eigen::Index i = 0; i < terms.size(); ++i) {
    terms(i) = log_probability_(i) + log_policy(static_cast<std::size_t>(i), heading);
  }
  return log_sum_exp(terms);
}

void cell_log_likelihoods(const StepEvidence& evidence, double beta,
                          Eigen::VectorXd& log_likelihood, const std::vector<double>* log_sums) {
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
    const double known = kept && log_sums ? (*log_sums)[cell] : std::nan("");
    log_likelihood(i) = std::isnan(known)
                            ? lmdp_log_probability_of_values(column, lowest, beta, heading)
                            : lmdp_log_probability_of_values(column, lowest, beta, heading, known);
  }
}

LikelihoodScheme::LikelihoodScheme(RunFitOptions options) : options_(std::move(options)) {
  options_.likelihood.validate();
}

namespace {

// The fits' profile and grid-fit sigmas follow the run's prior (docs/model.md 6): those of its
// grid, rather than the study grid's, when the options hold the defaults (options a caller set
// are kept). For the study's grid they are the defaults.
void follow_prior(const std::vector<FieldParameters>& support, LikelihoodOptions& options) {
  const LikelihoodOptions defaults;
  if (options.profile_sigmas != defaults.profile_sigmas ||
      options.grid_fit_sigmas != defaults.grid_fit_sigmas) {
    return;
  }
  std::vector<double> sigmas;
  for (const FieldParameters& cell : support) sigmas.push_back(cell.sigma);
  options.profile_sigmas = profile_sigmas_of_grid(sigmas);
  options.grid_fit_sigmas = grid_fit_sigmas_of_grid(std::move(sigmas));
}

}  // namespace

void LikelihoodScheme::begin_run(const RunContext& context) {
  support_ = &context.simulator.support();
  if (support_->empty()) {
    throw std::invalid_argument("the likelihood scheme needs a discrete prior");
  }
  last_log_probability_ =
      Eigen::VectorXd::Constant(static_cast<Eigen::Index>(support_->size()),
                                -std::log(static_cast<double>(support_->size())));
  mixture_ = PolicyMixture();
  trajectory_ = &context.trajectory;
  run_options_ = options_;
  run_options_.likelihood.field_evaluation = context.simulator.field_evaluation();
  follow_prior(*support_, run_options_.likelihood);
  bank_.reset();
  bank_columns_.clear();
  const int steps = context.trajectory.size();
  if (steps == 0 || steps > kMaxBankedSteps) {
    if (fit_subsets_) {
      fits_ = fit_run(context.trajectory, run_options_);
      return;
    }
    // Only the prefixes, each as fit_run() fits it (the same bits).
    fits_ = RunFits{};
    fits_.checkpoints = run_checkpoints(steps, run_options_);
    for (const int checkpoint : fits_.checkpoints) {
      fits_.checkpoint_betas.push_back(
          checkpoint_beta(context.trajectory, checkpoint, run_options_, nullptr));
    }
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
  bank_.emplace(std::move(sigmas), steps);
}

void LikelihoodScheme::forecast(const ForecastEvidence& evidence, HeadingForecast& out) const {
  const double beta = fits_.beta_before(evidence.index);
  if (std::isnan(beta)) {  // no beta before the first checkpoint: nothing to forecast with
    out.set_uniform();
    return;
  }
  if (!std::isfinite(beta)) {
    throw NumericalError("likelihood scheme: no finite beta for step " +
                         std::to_string(evidence.index));
  }
  mixture_.reset(evidence, beta, *support_, last_log_probability_);
  std::array<double, kHeadingCount> masses{};
  const double kept = last_log_probability_.maxCoeff() - kNegligibleCell;
  for (std::size_t i = 0; i < support_->size(); ++i) {
    const double log_p = last_log_probability_(static_cast<Eigen::Index>(i));
    if (log_p >= kept) mixture_.add_cell(i, std::exp(log_p), masses);
  }
  out.set_masses(masses, &mixture_, kMixtureExactBelow);
  out.set_temperature({"beta", beta});
}

void LikelihoodScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
  if (bank_) {
    if (evidence.index != bank_->size()) {
      throw std::logic_error("likelihood scheme: step " + std::to_string(evidence.index) +
                             " out of order (expected " + std::to_string(bank_->size()) + ")");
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
    // The prefix of the next step's checkpoint, steps 0 .. index, all banked now: fitted here,
    // so that the forecast of that step, made before the step is seen, has its beta.
    const std::size_t fitted = fits_.checkpoint_betas.size();
    if (fitted < fits_.checkpoints.size() && fits_.checkpoints[fitted] == evidence.index + 1) {
      fits_.checkpoint_betas.push_back(
          checkpoint_beta(*trajectory_, evidence.index + 1, run_options_, &*bank_));
    }
  }
  const double beta = fits_.beta_before(evidence.index);
  posterior.particles = support_;
  posterior.on_support = true;
  posterior.headings = evidence.headings;
  if (std::isnan(beta)) {
    // Nothing seen yet: the uniform prior.
    posterior.log_probability.setConstant(static_cast<Eigen::Index>(support_->size()),
                                          -std::log(static_cast<double>(support_->size())));
    last_log_probability_ = posterior.log_probability;
    return;
  }
  if (!std::isfinite(beta)) {
    throw NumericalError("likelihood scheme: no finite beta for step " +
                         std::to_string(evidence.index));
  }
  // From the evidence's per-cell values, with the normalisers the forecast of this step formed
  // from the same values where it formed them (one pass of exponentials a cell, the same bits).
  cell_log_likelihoods(evidence, beta, posterior.log_probability,
                       mixture_.log_sums(evidence.index, beta));
  normalise_log_weights(posterior.log_probability);  // uniform prior: posterior = likelihood
  last_log_probability_ = posterior.log_probability;
}

void LikelihoodScheme::end_run() {
  if (bank_ && bank_->size() != trajectory_->size()) {
    throw std::logic_error("likelihood scheme: the run ended after " +
                           std::to_string(bank_->size()) + " of its " +
                           std::to_string(trajectory_->size()) + " steps");
  }
  if (!fit_subsets_) {
    fits_.all = fits_.primary = fits_.secondary =
        unfitted_fit("not-fitted", "not fitted", "subset fits not requested");
  } else if (bank_) {
    fit_subsets(*trajectory_, run_options_, &*bank_, fits_);
  }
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

const RunFits* likelihood_run_fits(const std::vector<std::unique_ptr<Scheme>>& schemes) {
  const RunFits* fits = nullptr;
  for (const auto& scheme : schemes) {
    if (const auto* likelihood = dynamic_cast<const LikelihoodScheme*>(scheme.get())) {
      fits = &likelihood->fits();
    }
  }
  return fits;
}

void skip_likelihood_subset_fits(std::vector<std::unique_ptr<Scheme>>& schemes) {
  for (const auto& scheme : schemes) {
    if (auto* likelihood = dynamic_cast<LikelihoodScheme*>(scheme.get())) {
      likelihood->set_fit_subsets(false);
    }
  }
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

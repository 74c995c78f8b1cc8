#include <cmath>
#include <stdexcept>

#include <boost/math/tools/minima.hpp>

#include <abcirl/abc/exponential.h>
#include <abcirl/abc/fitted_exponential_scheme.h>
#include <abcirl/abc/forecast.h>
#include <abcirl/abc/kernel.h>
#include <abcirl/core/format.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {

FittedExponentialScheme::FittedExponentialScheme(int first, int growth)
    : first_(first), growth_(growth) {
  if (first_ < 1) throw std::invalid_argument("fitted-exponential: first must be >= 1");
  if (growth_ < 2) throw std::invalid_argument("fitted-exponential: growth must be >= 2");
}

double FittedExponentialScheme::fit_gamma(double mean_distance) {
  if (!(mean_distance > 0.0)) return kGammaMax;
  const auto negative_log_likelihood = [&](double log_gamma) {
    const double gamma = std::exp(log_gamma);
    return -exponential_log_likelihood(gamma, mean_distance, 1.0,
                                       log_exponential_normaliser(gamma));
  };
  // Concave in gamma, so one minimum; searched in log gamma, to 40 bits.
  const auto [log_gamma, value] = boost::math::tools::brent_find_minima(
      negative_log_likelihood, std::log(kGammaMin), std::log(kGammaMax), 40);
  (void)value;
  return std::exp(log_gamma);
}

void FittedExponentialScheme::begin_run(const RunContext& context) {
  support_ = &context.prior.support();
  if (support_->empty()) throw std::invalid_argument("fitted-exponential needs a discrete prior");
  distance_sums_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(support_->size()));
  seen_ = 0;
  next_checkpoint_ = first_;
  gamma_ = 0.0;
  fitted_.clear();
  last_log_probability_ = Eigen::VectorXd::Constant(
      distance_sums_.size(), -std::log(static_cast<double>(support_->size())));
  profile_ready_ = false;
  pending_checkpoint_ = -1;
}

double FittedExponentialScheme::gamma_for_next_step() const {
  if (seen_ != next_checkpoint_) return gamma_;
  // A checkpoint reached: gamma from the steps before this one only (computed once, by the
  // forecast or the step, whichever comes first).
  if (pending_checkpoint_ != seen_) {
    pending_gamma_ = fit_gamma(distance_sums_.minCoeff() / static_cast<double>(seen_));
    pending_checkpoint_ = seen_;
  }
  return pending_gamma_;
}

void FittedExponentialScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
  if (seen_ == next_checkpoint_) {
    gamma_ = gamma_for_next_step();
    fitted_.emplace_back(seen_, gamma_);
    next_checkpoint_ = next_checkpoint_ > (1 << 29) / growth_ ? -1 : next_checkpoint_ * growth_;
  }
  posterior.particles = support_;
  posterior.on_support = true;
  posterior.headings = evidence.headings;
  // gamma 0: the uniform prior.
  exponential_log_weights(gamma_, evidence.distances, posterior.log_probability);
  normalise_log_weights(posterior.log_probability);
  last_log_probability_ = posterior.log_probability;
  distance_sums_ += evidence.distances;
  ++seen_;
}

void FittedExponentialScheme::forecast(const ForecastEvidence& evidence,
                                       HeadingForecast& out) const {
  // The kernel of the forecast step: gamma of the last checkpoint at or before it (fitted on
  // the steps before it), flat before the first.
  const double gamma = gamma_for_next_step();
  if (gamma != last_gamma_ || !profile_ready_) {
    profile_ = KernelProfile::exponential(gamma);
    last_gamma_ = gamma;
    profile_ready_ = true;
  }
  forecaster_.forecast(last_log_probability_, *evidence.headings, profile_, out);
  if (gamma > 0.0) out.set_temperature({"gamma", gamma});
}

std::vector<std::pair<std::string, std::string>> FittedExponentialScheme::run_facts() const {
  std::vector<std::pair<std::string, std::string>> facts;
  for (const auto& [step, gamma] : fitted_) {
    facts.emplace_back("gamma_before_step_" + std::to_string(step), format_double(gamma));
  }
  return facts;
}

}  // namespace abcirl

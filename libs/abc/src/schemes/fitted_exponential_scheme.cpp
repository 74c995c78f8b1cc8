#include <array>
#include <cmath>
#include <stdexcept>

#include <boost/math/tools/minima.hpp>

#include <abcirl/abc/fitted_exponential_scheme.h>
#include <abcirl/abc/kernel.h>
#include <abcirl/core/format.h>
#include <abcirl/numerics/log_sum_exp.h>
#include <abcirl/world/geometry.h>

namespace abcirl {
namespace {

// |b_h - b_360| for h = 1..360: the distances from one boundary state to every boundary state,
// computed as predicted_distance() does (positions x + 0.13 u(h)), here at x = 0.
const std::array<double, kHeadingCount>& boundary_distances() {
  static const std::array<double, kHeadingCount> distances = [] {
    std::array<double, kHeadingCount> d{};
    const Vec2 reference = kStepLength * heading_vector(kHeadingCount);
    for (int h = 1; h <= kHeadingCount; ++h) {
      d[static_cast<std::size_t>(h - 1)] = (kStepLength * heading_vector(h) - reference).norm();
    }
    return d;
  }();
  return distances;
}

// log Z(gamma) = log sum_h exp(-gamma |b_h - b_360|); the term h = 360 is 1, so no underflow.
double log_normaliser(double gamma) {
  double sum = 0.0;
  for (const double d : boundary_distances()) sum += std::exp(-gamma * d);
  return std::log(sum);
}

}  // namespace

FittedExponentialScheme::FittedExponentialScheme(int first, int growth)
    : first_(first), growth_(growth) {
  if (first_ < 1) throw std::invalid_argument("fitted-exponential: first must be >= 1");
  if (growth_ < 2) throw std::invalid_argument("fitted-exponential: growth must be >= 2");
}

double FittedExponentialScheme::fit_gamma(double mean_distance) {
  if (!(mean_distance > 0.0)) return kGammaMax;
  const auto negative_log_likelihood = [&](double log_gamma) {
    const double gamma = std::exp(log_gamma);
    return gamma * mean_distance + log_normaliser(gamma);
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
}

void FittedExponentialScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
  // A checkpoint reached: gamma from the steps before this one only.
  if (seen_ == next_checkpoint_) {
    gamma_ = fit_gamma(distance_sums_.minCoeff() / static_cast<double>(seen_));
    fitted_.emplace_back(seen_, gamma_);
    next_checkpoint_ = next_checkpoint_ > (1 << 29) / growth_ ? -1 : next_checkpoint_ * growth_;
  }
  posterior.particles = support_;
  posterior.on_support = true;
  posterior.headings = evidence.headings;
  posterior.log_probability = -gamma_ * evidence.distances;  // gamma 0: the uniform prior
  normalise_log_weights(posterior.log_probability);
  distance_sums_ += evidence.distances;
  ++seen_;
}

std::vector<std::pair<std::string, std::string>> FittedExponentialScheme::run_facts() const {
  std::vector<std::pair<std::string, std::string>> facts;
  for (const auto& [step, gamma] : fitted_) {
    facts.emplace_back("gamma_before_step_" + std::to_string(step), format_double(gamma));
  }
  return facts;
}

}  // namespace abcirl

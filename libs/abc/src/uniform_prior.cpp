#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <abcirl/abc/prior.h>
#include <abcirl/core/random.h>

namespace abcirl {

UniformPrior::UniformPrior(double sigma_low, double sigma_high, double alpha_low, double alpha_high)
    : sigma_low_(sigma_low),
      sigma_high_(sigma_high),
      alpha_low_(alpha_low),
      alpha_high_(alpha_high) {
  if (!(sigma_low_ > 0.0) || !(sigma_high_ > sigma_low_) || !std::isfinite(sigma_high_) ||
      !(alpha_low_ >= 0.0) || !(alpha_high_ > alpha_low_) || !(alpha_high_ <= 1.0)) {
    throw std::invalid_argument(
        "UniformPrior: need 0 < sigma_low < sigma_high and "
        "0 <= alpha_low < alpha_high <= 1");
  }
}

bool UniformPrior::contains(const FieldParameters& theta) const {
  return theta.sigma >= sigma_low_ && theta.sigma <= sigma_high_ && theta.alpha >= alpha_low_ &&
         theta.alpha <= alpha_high_;
}

double UniformPrior::log_density(const FieldParameters& theta) const {
  if (!contains(theta)) return -std::numeric_limits<double>::infinity();
  return -std::log((sigma_high_ - sigma_low_) * (alpha_high_ - alpha_low_));
}

std::vector<FieldParameters> UniformPrior::sample(std::size_t count,
                                                  std::mt19937_64& generator) const {
  std::vector<FieldParameters> draws;
  draws.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double sigma = sigma_low_ + (sigma_high_ - sigma_low_) * portable_uniform(generator);
    const double alpha = alpha_low_ + (alpha_high_ - alpha_low_) * portable_uniform(generator);
    draws.push_back({sigma, alpha});
  }
  return draws;
}

UniformPrior GridPrior::hull() const {
  const auto half_spacing = [](const std::vector<double>& axis, bool last) {
    if (axis.size() < 2) return 0.05;  // one value: a cell of width 0.1, the study's spacing
    return last ? 0.5 * (axis[axis.size() - 1] - axis[axis.size() - 2]) : 0.5 * (axis[1] - axis[0]);
  };
  const auto [sigma_min, sigma_max] = std::minmax_element(sigmas_.begin(), sigmas_.end());
  const auto [alpha_min, alpha_max] = std::minmax_element(alphas_.begin(), alphas_.end());
  // Edges within rounding of 0 or 1 (0.05 - 0.1 / 2 is 7e-18 in doubles) are those bounds.
  const auto snap = [](double alpha) {
    if (alpha < 1e-9) return 0.0;
    return alpha > 1.0 - 1e-9 ? 1.0 : alpha;
  };
  return UniformPrior(*sigma_min, *sigma_max + half_spacing(sigmas_, true),
                      snap(*alpha_min - half_spacing(alphas_, false)),
                      snap(*alpha_max + half_spacing(alphas_, true)));
}

}  // namespace abcirl

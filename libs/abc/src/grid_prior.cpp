#include <cmath>
#include <limits>
#include <stdexcept>

#include <abcirl/abc/prior.h>

namespace abcirl {

GridPrior::GridPrior(std::vector<double> sigmas, std::vector<double> alphas)
    : sigmas_(std::move(sigmas)), alphas_(std::move(alphas)) {
  if (sigmas_.empty() || alphas_.empty()) throw std::invalid_argument("GridPrior: empty axis");
  for (const double sigma : sigmas_) {
    for (const double alpha : alphas_) cells_.push_back({sigma, alpha});
  }
}

GridPrior GridPrior::study_grid() {
  std::vector<double> sigmas;
  std::vector<double> alphas;
  // Written as k/10 + 0.05 in decimal so each value is the double nearest 0.05, 0.15, ...
  const double sigma_values[] = {0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65,
                                 0.75, 0.85, 0.95, 1.05, 1.15, 1.25, 1.35};
  const double alpha_values[] = {0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95};
  sigmas.assign(std::begin(sigma_values), std::end(sigma_values));
  alphas.assign(std::begin(alpha_values), std::end(alpha_values));
  return GridPrior(sigmas, alphas);
}

double GridPrior::log_density(const FieldParameters& theta) const {
  for (const FieldParameters& cell : cells_) {
    if (cell.sigma == theta.sigma && cell.alpha == theta.alpha) {
      return -std::log(static_cast<double>(cells_.size()));
    }
  }
  return -std::numeric_limits<double>::infinity();
}

std::vector<FieldParameters> GridPrior::sample(std::size_t count,
                                               std::mt19937_64& generator) const {
  std::vector<FieldParameters> draws;
  draws.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    // Portable: the same modulo mapping on every platform (no std::uniform_int_distribution).
    draws.push_back(cells_[generator() % cells_.size()]);
  }
  return draws;
}

}  // namespace abcirl

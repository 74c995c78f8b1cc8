#include <cmath>
#include <limits>
#include <stdexcept>

#include <abcirl/abc/prior.h>
#include <abcirl/controllers/study_grid.h>

namespace abcirl {

GridPrior::GridPrior(std::vector<double> sigmas, std::vector<double> alphas)
    : sigmas_(std::move(sigmas)), alphas_(std::move(alphas)) {
  if (sigmas_.empty() || alphas_.empty()) throw std::invalid_argument("GridPrior: empty axis");
  for (const double sigma : sigmas_) {
    for (const double alpha : alphas_) cells_.push_back({sigma, alpha});
  }
}

GridPrior GridPrior::study_grid() { return GridPrior(study_grid_sigmas(), study_grid_alphas()); }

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

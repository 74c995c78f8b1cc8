#pragma once

#include <abcirl/controllers/fields.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace abcirl {

/// A prior over theta = (sigma, alpha). Discrete priors expose their support, which schemes and
/// metrics use as cells; continuous priors (for later samplers) return an empty support and
/// are sampled instead.
class Prior {
 public:
  virtual ~Prior() = default;
  virtual std::string name() const = 0;
  /// The support of a discrete prior, in cell order; empty for a continuous prior.
  virtual const std::vector<FieldParameters>& support() const = 0;
  /// log prior mass (discrete) or density (continuous) of each support point / of `theta`.
  virtual double log_density(const FieldParameters& theta) const = 0;
  /// `count` draws, from a generator the caller owns, so that a result can be reproduced.
  virtual std::vector<FieldParameters> sample(std::size_t count,
                                              std::mt19937_64& generator) const = 0;
};

/// The study's uniform grid (SPEC.md 4): sigma in {0.05, 0.15, ..., 1.35} (14 values), alpha in
/// {0.05, 0.15, ..., 0.95} (10 values); cell i = 10 * sigma_index + alpha_index.
class GridPrior : public Prior {
 public:
  GridPrior(std::vector<double> sigmas, std::vector<double> alphas);
  /// The grid of SPEC.md 4.
  static GridPrior study_grid();

  std::string name() const override { return "grid"; }
  const std::vector<FieldParameters>& support() const override { return cells_; }
  double log_density(const FieldParameters& theta) const override;
  std::vector<FieldParameters> sample(std::size_t count,
                                      std::mt19937_64& generator) const override;

  const std::vector<double>& sigmas() const { return sigmas_; }
  const std::vector<double>& alphas() const { return alphas_; }
  int cell(int sigma_index, int alpha_index) const {
    return sigma_index * static_cast<int>(alphas_.size()) + alpha_index;
  }
  int sigma_index(int cell) const { return cell / static_cast<int>(alphas_.size()); }
  int alpha_index(int cell) const { return cell % static_cast<int>(alphas_.size()); }

 private:
  std::vector<double> sigmas_;
  std::vector<double> alphas_;
  std::vector<FieldParameters> cells_;
};

}  // namespace abcirl

#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <abcirl/controllers/fields.h>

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

class UniformPrior;

/// The study's uniform grid (docs/model.md 4): sigma in {0.05, 0.15, ..., 1.35} (14 values), alpha
/// in {0.05, 0.15, ..., 0.95} (10 values); cell i = 10 * sigma_index + alpha_index.
class GridPrior : public Prior {
 public:
  GridPrior(std::vector<double> sigmas, std::vector<double> alphas);
  /// The grid of docs/model.md 4.
  static GridPrior study_grid();
  /// The continuous uniform prior over the box the cells cover: each axis from half a spacing
  /// below its first value to half a spacing above its last, except that sigma starts at the
  /// first value (sigma must be > 0; docs/model.md 6 searches from 0.05) and alpha stays in
  /// [0, 1]. For the study's grid: sigma in [0.05, 1.4], alpha in [0, 1].
  UniformPrior hull() const;

  std::string name() const override { return "grid"; }
  const std::vector<FieldParameters>& support() const override { return cells_; }
  double log_density(const FieldParameters& theta) const override;
  std::vector<FieldParameters> sample(std::size_t count, std::mt19937_64& generator) const override;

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

/// A continuous uniform prior over a box of (sigma, alpha), for samplers whose particles are not
/// cells (the "smc" scheme) and for drawing calibration truths. Its support() is empty.
class UniformPrior : public Prior {
 public:
  /// std::invalid_argument unless 0 < sigma_low < sigma_high (finite) and
  /// 0 <= alpha_low < alpha_high <= 1.
  UniformPrior(double sigma_low, double sigma_high, double alpha_low, double alpha_high);

  std::string name() const override { return "uniform"; }
  const std::vector<FieldParameters>& support() const override { return no_cells_; }
  /// -log(area) inside the closed box, -infinity outside.
  double log_density(const FieldParameters& theta) const override;
  bool contains(const FieldParameters& theta) const;
  /// Each draw takes sigma, then alpha, from portable uniforms (core/random.h).
  std::vector<FieldParameters> sample(std::size_t count, std::mt19937_64& generator) const override;

  double sigma_low() const { return sigma_low_; }
  double sigma_high() const { return sigma_high_; }
  double alpha_low() const { return alpha_low_; }
  double alpha_high() const { return alpha_high_; }

 private:
  double sigma_low_, sigma_high_, alpha_low_, alpha_high_;
  std::vector<FieldParameters> no_cells_;
};

}  // namespace abcirl

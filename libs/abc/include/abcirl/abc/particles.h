#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>

#include <abcirl/controllers/fields.h>

// What the particle schemes (smc, smc-subsample) share: resampling, the effective sample size
// and the scale of their random-walk moves.
namespace abcirl {

/// Systematic resampling (one portable uniform): `count` indices into `weights` (normalised,
/// linear), ascending. O(count + weights.size()).
std::vector<int> systematic_resample(const Eigen::VectorXd& weights, int count,
                                     std::mt19937_64& generator);

/// 1 / sum w_i^2 of normalised log weights.
double effective_sample_size(const Eigen::VectorXd& log_weights);

/// Mean and covariance (divided by n) of the (sigma, alpha) of equally weighted particles.
struct PopulationMoments {
  Eigen::Vector2d mean;
  Eigen::Matrix2d covariance;
};
PopulationMoments population_moments(const std::vector<FieldParameters>& particles);

/// Lower Cholesky factor of the random-walk proposal covariance for a population of equally
/// weighted particles: (2.38^2 / 2) times the population's covariance of (sigma, alpha) (Roberts,
/// Gelman & Gilks 1997, d = 2), with a floor of 1e-10 on the variances so that a population
/// collapsed onto one point still moves.
Eigen::Matrix2d random_walk_factor(const std::vector<FieldParameters>& particles);
Eigen::Matrix2d random_walk_factor(const PopulationMoments& moments);

}  // namespace abcirl

#include <Eigen/Cholesky>

#include <abcirl/abc/particles.h>
#include <abcirl/core/random.h>

namespace abcirl {
namespace {

constexpr double kProposalScale = 2.38 * 2.38 / 2.0;
constexpr double kProposalFloor = 1e-10;

}  // namespace

double effective_sample_size(const Eigen::VectorXd& log_weights) {
  if (log_weights.size() == 0) return 0.0;
  return 1.0 / (2.0 * log_weights.array()).exp().sum();
}

std::vector<int> systematic_resample(const Eigen::VectorXd& weights, int count,
                                     std::mt19937_64& generator) {
  std::vector<int> indices;
  indices.reserve(static_cast<std::size_t>(count));
  const double offset = portable_uniform(generator);
  double cumulative = weights.size() > 0 ? weights(0) : 0.0;
  Eigen::Index i = 0;
  for (int k = 0; k < count; ++k) {
    const double position = (k + offset) / count;
    while (position > cumulative && i + 1 < weights.size()) cumulative += weights(++i);
    indices.push_back(static_cast<int>(i));
  }
  return indices;
}

PopulationMoments population_moments(const std::vector<FieldParameters>& particles) {
  const auto n = static_cast<Eigen::Index>(particles.size());
  Eigen::Matrix<double, Eigen::Dynamic, 2> points(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    points(i, 0) = particles[static_cast<std::size_t>(i)].sigma;
    points(i, 1) = particles[static_cast<std::size_t>(i)].alpha;
  }
  const Eigen::RowVector2d mean = points.colwise().mean();
  const Eigen::Matrix<double, Eigen::Dynamic, 2> centred = points.rowwise() - mean;
  return {mean.transpose(),
          (centred.transpose() * centred) / static_cast<double>(std::max<Eigen::Index>(n, 1))};
}

Eigen::Matrix2d random_walk_factor(const PopulationMoments& moments) {
  Eigen::Matrix2d covariance = kProposalScale * moments.covariance;
  covariance.diagonal().array() += kProposalFloor;
  return covariance.llt().matrixL();
}

Eigen::Matrix2d random_walk_factor(const std::vector<FieldParameters>& particles) {
  return random_walk_factor(population_moments(particles));
}

}  // namespace abcirl

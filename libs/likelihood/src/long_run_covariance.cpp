#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <abcirl/core/random.h>
#include <abcirl/likelihood/long_run_covariance.h>

namespace abcirl {

double bartlett_bandwidth(const Eigen::MatrixXd& scores) {
  const Eigen::Index n = scores.cols();
  if (n < 3) return 0.0;
  double numerator = 0.0;
  double denominator = 0.0;
  for (Eigen::Index i = 0; i < scores.rows(); ++i) {
    const auto series = scores.row(i);
    const double lagged = series.head(n - 1).squaredNorm();
    if (!(lagged > 0.0)) continue;  // a component without variation carries no information
    const double rho = std::clamp(series.tail(n - 1).dot(series.head(n - 1)) / lagged, -0.97, 0.97);
    numerator += 4.0 * rho * rho / (std::pow(1.0 - rho, 6) * (1.0 + rho) * (1.0 + rho));
    denominator += 1.0 / std::pow(1.0 - rho, 4);
  }
  if (!(denominator > 0.0)) return 0.0;
  const double bandwidth = 1.1447 * std::cbrt(numerator / denominator * static_cast<double>(n));
  return std::min(bandwidth, static_cast<double>(n - 1));
}

Eigen::MatrixXd newey_west_covariance(const Eigen::MatrixXd& scores, double bandwidth) {
  const Eigen::Index n = scores.cols();
  Eigen::MatrixXd covariance = scores * scores.transpose();
  for (Eigen::Index lag = 1; lag < n && static_cast<double>(lag) < bandwidth; ++lag) {
    const double weight = 1.0 - static_cast<double>(lag) / bandwidth;
    const Eigen::MatrixXd cross = scores.rightCols(n - lag) * scores.leftCols(n - lag).transpose();
    covariance += weight * (cross + cross.transpose());
  }
  return covariance;
}

Eigen::MatrixXd block_bootstrap_covariance(const Eigen::MatrixXd& scores, int block_length,
                                           int replicates, std::uint64_t seed) {
  if (replicates < 2) throw std::invalid_argument("block bootstrap: needs 2 or more replicates");
  const Eigen::Index n = scores.cols();
  const Eigen::Index k = scores.rows();
  if (n == 0) return Eigen::MatrixXd::Zero(k, k);
  const Eigen::Index length = std::clamp<Eigen::Index>(block_length, 1, n);
  // Prefix sums: a block's sum is one difference.
  Eigen::MatrixXd prefix = Eigen::MatrixXd::Zero(k, n + 1);
  for (Eigen::Index t = 0; t < n; ++t) prefix.col(t + 1) = prefix.col(t) + scores.col(t);
  const Eigen::Index starts = n - length + 1;
  std::mt19937_64 generator(seed);
  Eigen::MatrixXd sums(k, replicates);
  for (int r = 0; r < replicates; ++r) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(k);
    for (Eigen::Index filled = 0; filled < n; filled += length) {
      const auto start = std::min<Eigen::Index>(
          static_cast<Eigen::Index>(portable_uniform(generator) * static_cast<double>(starts)),
          starts - 1);
      const Eigen::Index take = std::min(length, n - filled);  // the last block is cut
      sum += prefix.col(start + take) - prefix.col(start);
    }
    sums.col(r) = sum;
  }
  const Eigen::VectorXd mean = sums.rowwise().mean();
  const Eigen::MatrixXd centred = sums.colwise() - mean;
  return centred * centred.transpose() / static_cast<double>(replicates - 1);
}

}  // namespace abcirl

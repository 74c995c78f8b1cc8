#include <cmath>

#include <abcirl/abc/builtin_kernels.h>

namespace abcirl {
double population_standard_deviation(const Eigen::VectorXd& values) {
  // Exactly 0 when every value is equal (the mean of equal doubles need not equal them).
  if (values.size() == 0 || values.minCoeff() == values.maxCoeff()) return 0.0;
  const double mean = values.mean();
  return std::sqrt((values.array() - mean).square().mean());
}

double StepScaledKernel::step_scale(const Eigen::VectorXd& distances) const {
  return population_standard_deviation(distances);
}

void StepScaledKernel::log_weights(const Eigen::VectorXd& distances, Eigen::VectorXd& out) const {
  log_weights_at_scale(distances, step_scale(distances), out);
}

void StepScaledKernel::log_weights_at_scale(const Eigen::VectorXd& distances, double scale,
                                            Eigen::VectorXd& out) const {
  if (scale == 0.0) {  // every cell predicts the same: no information, uniform posterior
    out = Eigen::VectorXd::Zero(distances.size());
    return;
  }
  log_weights_at_width(distances, bandwidth_ * scale, out);
}

void GaussianKernel::log_weights_at_width(const Eigen::VectorXd& distances, double width,
                                          Eigen::VectorXd& out) const {
  out = -distances.array().square() / width;
}

void GaussianVarianceKernel::log_weights_at_width(const Eigen::VectorXd& distances, double width,
                                                  Eigen::VectorXd& out) const {
  out = -distances.array().square() / (2.0 * width * width);
}

}  // namespace abcirl

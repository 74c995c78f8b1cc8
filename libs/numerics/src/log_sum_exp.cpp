#include <cmath>
#include <limits>

#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {

double log_sum_exp(const Eigen::VectorXd& values) {
  if (values.size() == 0) return -std::numeric_limits<double>::infinity();
  const double top = values.maxCoeff();
  if (!std::isfinite(top)) return top;
  return top + std::log((values.array() - top).exp().sum());
}

void normalise_log_weights(Eigen::VectorXd& log_weights) {
  if (log_weights.size() == 0) return;
  // Shift by the maximum first: when the weights are huge in magnitude (a Gaussian kernel with
  // a tiny s), subtracting log(n) from them directly would lose it to rounding.
  const double top = log_weights.maxCoeff();
  if (!std::isfinite(top)) return;
  log_weights.array() -= top;
  log_weights.array() -= std::log(log_weights.array().exp().sum());
}

}  // namespace abcirl

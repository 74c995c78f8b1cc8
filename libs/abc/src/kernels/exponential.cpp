#include <cmath>

#include <abcirl/abc/exponential.h>
#include <abcirl/abc/forecast.h>

namespace abcirl {

void exponential_log_weights(double gamma, const Eigen::VectorXd& distances, Eigen::VectorXd& out) {
  out = -gamma * distances;
}

double log_exponential_normaliser(double gamma) {
  // The offsets 1..179 occur twice around the circle, 0 and 180 once; the term of offset 0 is
  // 1, so the sum is at least 1 and nothing underflows.
  const Eigen::VectorXd& d = boundary_offset_distances();
  double sum = 1.0 + std::exp(-gamma * d(kMaxHeadingOffset));
  for (int offset = 1; offset < kMaxHeadingOffset; ++offset)
    sum += 2.0 * std::exp(-gamma * d(offset));
  return std::log(sum);
}

}  // namespace abcirl

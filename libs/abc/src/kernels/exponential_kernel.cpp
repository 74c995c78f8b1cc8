#include <abcirl/abc/kernels.h>

namespace abcirl {

void ExponentialKernel::log_weights(const Eigen::VectorXd& distances, Eigen::VectorXd& out) const {
  out = -gamma_ * distances;
}

}  // namespace abcirl

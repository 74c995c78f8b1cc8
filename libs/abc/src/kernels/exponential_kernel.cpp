#include <abcirl/abc/kernels.h>
#include <abcirl/core/format.h>

namespace abcirl {

std::string ExponentialKernel::spec() const { return "exponential:gamma=" + format_double(gamma_); }

void ExponentialKernel::log_weights(const Eigen::VectorXd& distances, Eigen::VectorXd& out) const {
  out = -gamma_ * distances;
}

}  // namespace abcirl

#include <abcirl/abc/builtin_kernels.h>
#include <abcirl/abc/exponential.h>

namespace abcirl {

void ExponentialKernel::log_weights(const Eigen::VectorXd& distances, Eigen::VectorXd& out) const {
  exponential_log_weights(gamma_, distances, out);
}

}  // namespace abcirl

#pragma once

#include <Eigen/Core>

namespace abcirl {

/// The exponential kernel's arithmetic (report eq. 6; docs/model.md 4), in one place for every
/// method that uses it: the "exponential" kernel, the fitted-exponential scheme's posterior and
/// its gamma fit, and the switching fit's emission.

/// log w = -gamma d for each distance: the kernel's unnormalised log weights. `out` is resized.
void exponential_log_weights(double gamma, const Eigen::VectorXd& distances, Eigen::VectorXd& out);

/// log Z(gamma) = log sum_h exp(-gamma |b_h - b_h*|) over the 360 boundary states around any
/// one of them (docs/model.md 4): the normaliser of the exponential kernel read as a
/// distribution over the next position; the same for every cell and step. gamma >= 0.
double log_exponential_normaliser(double gamma);

/// The log likelihood of `steps` observations (or a total weight of steps) whose distances sum
/// to `distance_sum`, under the kernel read as that distribution: -gamma sum d - steps log Z.
/// `log_normaliser` is log_exponential_normaliser(gamma), passed in by callers that reuse it.
inline double exponential_log_likelihood(double gamma, double distance_sum, double steps,
                                         double log_normaliser) {
  return -gamma * distance_sum - steps * log_normaliser;
}

}  // namespace abcirl

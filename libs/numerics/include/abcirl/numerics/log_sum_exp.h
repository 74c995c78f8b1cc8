#pragma once

#include <Eigen/Core>

// Log-domain sums shared by ABC (normalising kernel weights), the likelihood baseline and the
// analysis (masses of posteriors held as logs).
namespace abcirl {

/// log-sum-exp of a vector; -infinity for an empty one.
double log_sum_exp(const Eigen::VectorXd& values);

/// Normalises log weights in place so that exp() sums to one.
void normalise_log_weights(Eigen::VectorXd& log_weights);

}  // namespace abcirl

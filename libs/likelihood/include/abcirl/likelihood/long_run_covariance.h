#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace abcirl {

/// Dependence-robust "meat" matrices for the standard errors of the pooled MLE (docs/model.md 6).
/// The per-step scores s_t (one column per step, in time order) of one run are serially
/// dependent: obstacles move slowly and a takeover spans 10 steps, so the independence sandwich's
/// sum_t s_t s_t^T understates the variance of sum_t s_t. Both estimators below estimate
/// Var(sum_t s_t) instead, so that H^-1 (meat) H^-1 is the covariance of the estimate.

/// The Andrews (1991) AR(1) plug-in bandwidth of the Bartlett kernel: 1.1447 (a n)^(1/3) with
/// a = sum_i 4 rho_i^2 / ((1 - rho_i)^6 (1 + rho_i)^2) / sum_i 1 / (1 - rho_i)^4, rho_i the
/// first-order autocorrelation of component i (truncated to [-0.97, 0.97], as Andrews
/// advises). [choice] Each component weighs alike (Andrews' weights w_i = sigma_i^-4), so the
/// bandwidth does not depend on the scores' units. At most n - 1; 0 for fewer than 3 steps.
double bartlett_bandwidth(const Eigen::MatrixXd& scores);

/// The Newey-West (1987) estimate of Var(sum_t s_t) with the Bartlett kernel:
/// G_0 + sum_{l >= 1} (1 - l / bandwidth) (G_l + G_l^T) over the lags l < bandwidth, with
/// G_l = sum_t s_t s_{t-l}^T (uncentred: at the optimum the scores sum to about zero, and
/// bandwidth 0 gives the independence sandwich's sum_t s_t s_t^T). Positive semi-definite.
Eigen::MatrixXd newey_west_covariance(const Eigen::MatrixXd& scores, double bandwidth);

/// The moving-block bootstrap estimate of Var(sum_t s_t) (Kuensch 1989; applied to the scores,
/// the linearised bootstrap of an M-estimator): `replicates` resamples, each of
/// ceil(n / block_length) blocks of `block_length` consecutive steps with uniformly drawn starts
/// (portable draws from a std::mt19937_64 seeded with `seed`), cut to n steps; the sample
/// covariance of their sums. block_length is clamped to [1, n].
Eigen::MatrixXd block_bootstrap_covariance(const Eigen::MatrixXd& scores, int block_length,
                                           int replicates, std::uint64_t seed);

}  // namespace abcirl

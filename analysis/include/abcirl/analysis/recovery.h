#pragma once

#include <limits>
#include <span>
#include <vector>

namespace abcirl {

/// One run's pooled estimate of one parameter with its standard errors and, for sigma, its
/// 95% profile-likelihood interval (NaN when n/a; docs/model.md 6).
struct PooledEstimate {
  double value = 0.0;
  double se = 0.0;         ///< observed information
  double robust_se = 0.0;  ///< sandwich, steps independent
  bool identified = true;  ///< false: the data say nothing about it (not a recovery result)
  double hac_se = std::numeric_limits<double>::quiet_NaN();        ///< Newey-West (Bartlett)
  double bootstrap_se = std::numeric_limits<double>::quiet_NaN();  ///< moving blocks in the run
  double profile_lower = std::numeric_limits<double>::quiet_NaN();
  double profile_upper = std::numeric_limits<double>::quiet_NaN();
};

/// The kinds of 95% interval a pooled fit reports: estimate +- z se for the first four, the
/// chi-square(1) cut of the profile likelihood for the last.
enum class IntervalKind { kObservedInformation, kSandwich, kHac, kBlockBootstrap, kProfile };

/// How many runs have an interval of one kind, and how many of those cover their target.
struct Coverage {
  int intervals = 0;
  int covered = 0;
};

/// Coverage of `kind`'s intervals of estimates[k] for targets[k] (the spans have one length);
/// estimates that are not identified or not finite, and NaN targets, are left out.
Coverage interval_coverage(std::span<const PooledEstimate> estimates,
                           std::span<const double> targets, IntervalKind kind,
                           double z = 1.959963984540054);

/// The pseudo-true value for each run of a group (one AI, experiment and controller, one run
/// per obstacle set): the median of the identified estimates of the *other* runs, so that the
/// target that judges a run is not fitted on it. Under misspecification the MLE converges to
/// the pseudo-true theta (the model's parameter nearest the demonstrator in Kullback-Leibler
/// divergence), not to the truth; the median of long runs on other obstacle sets estimates it.
/// NaN for a run whose group has no other identified estimate.
std::vector<double> leave_one_out_pseudo_true(std::span<const PooledEstimate> estimates);

/// How a parameter is recovered over a group of runs (one AI of one experiment, one per
/// obstacle set): the spread of the estimates across runs beside the standard errors each run
/// claims, and how often each kind of 95% interval covers the truth.
struct RecoverySummary {
  int runs = 0;            ///< identified estimates summarised
  int not_identified = 0;  ///< estimates left out as not identified
  double median = 0.0;     ///< of the estimates (NaN without any)
  double spread = 0.0;     ///< sample standard deviation across runs (NaN below 2)
  double median_se = 0.0;  ///< of the available observed-information standard errors
  double median_robust_se = 0.0;
  int wald_intervals = 0;  ///< runs with an observed-information interval
  int wald_covered = 0;    ///< ... that covers the truth
  int robust_intervals = 0;
  int robust_covered = 0;
};

/// Summarises `estimates` against `truth` with intervals estimate +- z se (z = 1.96: 95%).
RecoverySummary summarize_recovery(std::span<const PooledEstimate> estimates, double truth,
                                   double z = 1.959963984540054);

/// Distance from `value` to the nearest of `grid` (a product grid's cell is the nearest value
/// in each coordinate): how far off the grid a truth lies, i.e. the best error a grid method
/// can reach. NaN for an empty grid.
double distance_to_grid(double value, std::span<const double> grid);

}  // namespace abcirl

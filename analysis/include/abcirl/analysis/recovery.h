#pragma once

#include <span>
#include <vector>

namespace abcirl {

/// One run's pooled estimate of one parameter with its two standard errors (NaN when n/a).
struct PooledEstimate {
  double value = 0.0;
  double se = 0.0;         ///< observed information
  double robust_se = 0.0;  ///< sandwich
  bool identified = true;  ///< false: the data say nothing about it (not a recovery result)
};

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

#pragma once

#include <vector>

#include <abcirl/likelihood/pooled_mle.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// What fit_run() fits.
struct RunFitOptions {
  LikelihoodOptions likelihood;
  /// Look-ahead-free betas for the per-step likelihood posterior: a fit on the steps before
  /// each checkpoint T_k = first_checkpoint * checkpoint_growth^k (k = 0, 1, ... while
  /// T_k < n); 0: none. The prefixes together cost about n / (checkpoint_growth - 1) steps'
  /// worth of weight solves at every scanned sigma, so the growth trades the freshness of the
  /// beta against that cost.
  int first_checkpoint = 50;
  int checkpoint_growth = 4;
};

/// The likelihood fits of one run (docs/model.md 6), each computed once and shared by the per-step
/// "likelihood" scheme and the `mle` rows of estimates.csv.
struct RunFits {
  PooledFit all;        ///< every step
  PooledFit primary;    ///< the primary controller's steps (a copy of `all` when it made all)
  PooledFit secondary;  ///< the secondary's ("no-steps" when it made none)
  /// Checkpoints T_k and the beta of the scan's best grid point on steps 0 .. T_k - 1.
  std::vector<int> checkpoints;
  std::vector<double> checkpoint_betas;

  /// The beta fitted on steps before `step` only: that of the last checkpoint T_k <= step;
  /// NaN before the first checkpoint (nothing has been seen yet).
  double beta_before(int step) const;
};

/// Fits every subset of `trajectory` with fit_pooled_mles(), sharing the scan's fields: all
/// steps, each controller's, and the prefixes of RunFitOptions::first_checkpoint (grid fits
/// only: a rough beta is all the per-step posterior needs, and it costs a fraction of a
/// refined fit). A subset whose fit fails is a failed fit (fit_pooled_mles()); a prefix whose
/// fit fails throws NumericalError, since the per-step posterior needs its beta. Otherwise
/// throws as fit_pooled_mle() does.
RunFits fit_run(const Trajectory& trajectory, const RunFitOptions& options = {});

/// The same fits in two parts, for a caller that sees the steps one by one with their fields
/// (the per-step likelihood scheme, which fills `bank` from the ABC evidence): the
/// checkpoints of a run of `steps` steps; the grid fit of the steps before one checkpoint
/// (its beta), from `bank` when it holds them; and the subsets' fits. Each result is the same
/// bits as fit_run()'s.
std::vector<int> run_checkpoints(int steps, const RunFitOptions& options);
double checkpoint_beta(const Trajectory& trajectory, int checkpoint, const RunFitOptions& options,
                       const FieldBank* bank);
/// Fills fits.all, .primary and .secondary (leaves the checkpoints as they are).
void fit_subsets(const Trajectory& trajectory, const RunFitOptions& options, const FieldBank* bank,
                 RunFits& fits);

}  // namespace abcirl

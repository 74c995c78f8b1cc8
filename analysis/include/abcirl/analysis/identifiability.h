#pragma once

#include <optional>
#include <string>
#include <vector>

#include <abcirl/results/records.h>

namespace abcirl {

/// Chi-square with 2 degrees of freedom at 95%, halved: the 95% profile-likelihood region of
/// (sigma, alpha) is where the profile NLL is within this of its minimum.
inline constexpr double kJointRegionNats = 2.9957322735539909;

/// The extent of a set of cells of (sigma, alpha).
struct CellExtent {
  int cells = 0;
  double sigma_low = 0.0, sigma_high = 0.0;
  double alpha_low = 0.0, alpha_high = 0.0;
};

/// A method's run-level posterior on the grid, summarised.
struct PosteriorShape {
  std::string method;
  double mode_sigma = 0.0, mode_alpha = 0.0;
  double mode_mass = 0.0;  ///< probability of the most probable cell
  /// Correlation of sigma and alpha under the posterior; empty when one cell holds all but
  /// 1e-6 of it (the correlation is then a rounding artefact).
  std::optional<double> correlation;
};

/// What one run's data (set 1 of an AI) pin down: its profile NLL over the grid (profile.csv)
/// and the run-level posteriors of the methods (run_posteriors.csv).
struct Identifiability {
  int ai = 0;
  long long set = 0;
  int n_steps = 0;
  double true_sigma = 0.0, true_alpha = 0.0;
  double best_sigma = 0.0, best_alpha = 0.0;  ///< the profile's lowest cell
  /// Profile NLL at the cell nearest the truth minus the lowest.
  double truth_cell_gap = 0.0;
  CellExtent region;  ///< cells within kJointRegionNats of the lowest
  CellExtent ridge;   ///< cells within `ridge_nats` of the lowest
  /// One nat per step of the run: the cells whose mean NLL per step is within one nat of the
  /// best cell's (the profile's differences grow with the run, so a fixed level would hold one
  /// cell of a long run and the whole grid of a short one).
  double ridge_nats = 0.0;
  /// Along the ridge: each sigma's best alpha, over the sigmas whose best cell is within
  /// ridge_nats; the alphas at the smallest and the largest of those sigmas, and the
  /// correlation of sigma and that best alpha (empty with fewer than 3 sigmas or no spread).
  double ridge_alpha_at_low_sigma = 0.0, ridge_alpha_at_high_sigma = 0.0;
  std::optional<double> ridge_correlation;
  /// Correlation of sigma and alpha of the pooled MLE (estimates.csv, observed information).
  std::optional<double> wald_correlation;
  std::vector<PosteriorShape> posteriors;  ///< in table order
};

/// One entry per AI with a profile (in order of the AIs), from the experiment's tables. The
/// truth comes from runs.csv, the Wald correlation from the `mle` row (subset all) of
/// estimates.csv for the same run.
std::vector<Identifiability> identifiability_of(const ExperimentResults& experiment);

}  // namespace abcirl

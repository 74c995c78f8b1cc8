#pragma once

#include <vector>

#include <abcirl/results/records.h>

namespace abcirl {

// Distributions of epsilon and of the posterior entropy pooled over groups of runs
// (docs/model.md 5; report Figs. 6-9).

/// log2 140, the entropy of a uniform posterior on the grid (docs/model.md 4).
inline constexpr double kMaxEntropyBits = 7.129283016944966;

/// Summaries of an epsilon distribution P(eps), eps = 0..180 degrees.
struct EpsilonSummary {
  double p0 = 0.0;      ///< P(eps = 0)
  double p_le2 = 0.0;   ///< P(eps <= 2)
  double mean = 0.0;    ///< mean eps in degrees
  double p_gt90 = 0.0;  ///< P(eps > 90): nearly opposite moves
};
EpsilonSummary summarize_epsilon(const std::vector<double>& probability);

/// The aggregate distribution of a group of steps: the mean of P_t over all its steps
/// (docs/model.md 5), i.e. the runs' distributions weighted by their step counts. Empty when the
/// group has no steps.
std::vector<double> pooled_epsilon(const std::vector<const EpsilonRecord*>& rows);

/// Summed 0.1-bit histogram of a group of entropy rows, as a share of the steps (72 bins).
/// Empty when the group has no steps.
std::vector<double> pooled_entropy_histogram(const std::vector<const EntropyRecord*>& rows);

/// Share of a group's steps whose entropy is below `bits` (a multiple of 0.1), from the
/// histograms; 0 without steps.
double share_of_steps_below(const std::vector<const EntropyRecord*>& rows, double bits);

/// Share of a group's steps within 0.01 bit of the maximum, weighted by step counts; 0 without
/// steps.
double pooled_near_max_share(const std::vector<const EntropyRecord*>& rows);

}  // namespace abcirl

#include <cmath>

#include <gtest/gtest.h>

#include "lmdp_samples.h"
#include <abcirl/core/error.h>
#include <abcirl/likelihood/profile_grid.h>

namespace abcirl {
namespace {

// Each cell is min over beta of the NLL: a brute-force scan of log beta never finds a lower
// value (beyond the solver's tolerance), and comes within a fine scan's resolution of it.
TEST(ProfileGrid, EachCellIsTheMinimumOverBetaOfABruteForceScan) {
  const Trajectory run = testing::first_steps(300);
  const std::vector<int> steps = all_steps(run);
  const std::vector<double> sigmas{0.35, 0.55, 0.95}, alphas{0.3, 0.72, 0.95};
  const ProfileGrid grid = profile_over_grid(run, steps, sigmas, alphas, {}, 1e-6);
  LikelihoodData data(run, steps);
  for (std::size_t s = 0; s < sigmas.size(); ++s) {
    data.set_sigma(sigmas[s]);
    for (std::size_t a = 0; a < alphas.size(); ++a) {
      // A coarse scan of log beta over the bounds, then a fine one around its best point (the
      // NLL is convex along beta, so the coarse scan's best is next to the minimum).
      const auto nll_at = [&](double log_beta) {
        return data.nll(lmdp_weights(alphas[a], std::exp(log_beta)));
      };
      double best = std::numeric_limits<double>::infinity(), best_log_beta = 0.0;
      for (double log_beta = std::log(1e-2); log_beta <= std::log(1e6); log_beta += 0.1) {
        const double value = nll_at(log_beta);
        if (value < best) {
          best = value;
          best_log_beta = log_beta;
        }
      }
      for (double log_beta = best_log_beta - 0.1; log_beta <= best_log_beta + 0.1;
           log_beta += 0.0005) {
        best = std::min(best, nll_at(log_beta));
      }
      const double cell = grid.nll(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a));
      EXPECT_LE(cell, best + 1e-5) << "sigma " << sigmas[s] << " alpha " << alphas[a];
      EXPECT_GE(cell, best - 1e-3 * std::abs(best))
          << "sigma " << sigmas[s] << " alpha " << alphas[a];
      const double beta = grid.beta(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a));
      EXPECT_NEAR(data.nll(lmdp_weights(alphas[a], beta)), cell, 1e-9 * std::abs(cell));
    }
  }
}

// The pooled MLE minimises over all three parameters: no cell of the profile grid is below it,
// and on LMDP data the cell nearest the truth is the grid's lowest.
TEST(ProfileGrid, NoCellBeatsThePooledMleAndTheTruthsCellIsLowest) {
  const Trajectory& base = testing::ai1_run();
  const Trajectory run = testing::resample_headings(base, testing::spread_steps(600, base.size()),
                                                    {0.55, 0.72}, 1000.0, 11);
  const std::vector<int> steps = all_steps(run);
  const std::vector<double> sigmas{0.35, 0.45, 0.55, 0.65, 0.75}, alphas{0.52, 0.62, 0.72, 0.82};
  const ProfileGrid grid = profile_over_grid(run, steps, sigmas, alphas);
  const PooledFit fit = fit_pooled_mle(run, steps);
  EXPECT_GE(grid.nll.minCoeff(), fit.nll - 1e-3);
  Eigen::Index s = 0, a = 0;
  grid.nll.minCoeff(&s, &a);
  EXPECT_EQ(sigmas[static_cast<std::size_t>(s)], 0.55);
  EXPECT_EQ(alphas[static_cast<std::size_t>(a)], 0.72);
  EXPECT_GT(grid.nll_evaluations, 0);
}

TEST(ProfileGrid, RefusesEmptyAxesAndAlphasOutsideTheBounds) {
  const Trajectory run = testing::first_steps(20);
  const std::vector<int> steps = all_steps(run);
  EXPECT_THROW(profile_over_grid(run, steps, {}, {0.5}), InputError);
  EXPECT_THROW(profile_over_grid(run, steps, {0.5}, {1.5}), InputError);
  EXPECT_THROW(profile_over_grid(run, steps, {-0.5}, {0.5}), InputError);
}

}  // namespace
}  // namespace abcirl

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/evaluation/calibration.h>

namespace abcirl {
namespace {

FineGrid unit_grid() { return FineGrid::over(UniformPrior(0.05, 1.4, 0.0, 1.0), 0.025); }

TEST(FineGrid, BinsCoverTheBoxEvenly) {
  const FineGrid fine = unit_grid();
  EXPECT_EQ(fine.sigma_bins, 54);
  EXPECT_EQ(fine.alpha_bins, 40);
  EXPECT_NEAR(fine.sigma_centre(0), 0.0625, 1e-12);
  EXPECT_EQ(fine.sigma_bin(1.4), 53);
  EXPECT_EQ(fine.alpha_bin(0.0), 0);
  EXPECT_EQ(fine.alpha_bin(0.0251), 1);
}

TEST(Calibration, CellMassIsSpreadUniformlyOverTheCellsBinsAndSumsToOne) {
  const GridPrior grid = GridPrior::study_grid();
  const FineGrid fine = unit_grid();
  Eigen::VectorXd log_p = Eigen::VectorXd::Constant(140, -1e300);
  log_p(grid.cell(5, 7)) = 0.0;  // all mass on (0.55, 0.75)
  const GridMass mass = mass_of_cells(grid, log_p, fine);
  EXPECT_NEAR(mass.sum(), 1.0, 1e-12);
  // Cell (0.55, 0.75) covers sigma [0.5, 0.6) and alpha [0.7, 0.8): 4 x 4 bins.
  EXPECT_NEAR(mass(fine.sigma_bin(0.51), fine.alpha_bin(0.71)), 1.0 / 16, 1e-12);
  EXPECT_NEAR(mass(fine.sigma_bin(0.59), fine.alpha_bin(0.79)), 1.0 / 16, 1e-12);
  EXPECT_EQ(mass(fine.sigma_bin(0.61), fine.alpha_bin(0.75)), 0.0);
  // The 50% set is the whole cell (its bins are tied): it covers any truth inside it.
  EXPECT_TRUE(highest_posterior_covers(mass, fine, {0.501, 0.799}, 0.5));
  EXPECT_FALSE(highest_posterior_covers(mass, fine, {0.62, 0.75}, 0.9));
  // Ranks: uniform inside the cell.
  const auto [rank_sigma, rank_alpha] = marginal_ranks(mass, fine, {0.525, 0.8});
  EXPECT_NEAR(rank_sigma, 0.25, 1e-12);
  EXPECT_NEAR(rank_alpha, 1.0, 1e-12);
}

TEST(Calibration, WassersteinOfShiftedPointMassesIsTheShiftAndKlIsZeroOnlyForEqualMasses) {
  const FineGrid fine = unit_grid();
  GridMass p = GridMass::Zero(fine.sigma_bins, fine.alpha_bins);
  GridMass q = p;
  p(10, 10) = 1.0;
  q(14, 10) = 1.0;
  const auto [w1_sigma, w1_alpha] = marginal_wasserstein(p, q, fine);
  EXPECT_NEAR(w1_sigma, 4 * fine.sigma_width, 1e-12);
  EXPECT_NEAR(w1_alpha, 0.0, 1e-12);
  EXPECT_NEAR(kl_from_reference(p, p), 0.0, 1e-5);
  EXPECT_GT(kl_from_reference(p, q), 10.0);  // q has no mass where p has all: the floor
  EXPECT_LT(kl_from_reference(p, q), std::log(54.0 * 40.0) + 13.9);
}

TEST(Calibration, WaldCoverageUsesTheChiSquareQuantileOfTwoDegreesOfFreedom) {
  const Eigen::Vector2d mean(0.5, 0.5);
  const Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity() * 0.01;
  // Mahalanobis radius 1: inside the 50% ellipse (radius^2 1.386), and radius 2 (4 > 1.386)
  // outside it but inside the 90% one (4.605).
  EXPECT_TRUE(wald_covers(mean, covariance, {0.6, 0.5}, 0.5));
  EXPECT_FALSE(wald_covers(mean, covariance, {0.7, 0.5}, 0.5));
  EXPECT_TRUE(wald_covers(mean, covariance, {0.7, 0.5}, 0.9));
}

TEST(Calibration, SimulationBasedRanksOfACalibratedPosteriorAreUniform) {
  // theta ~ U(0.2, 0.8) in alpha, x ~ N(theta, 0.05^2); the posterior is that normal truncated
  // to the prior, centred on x: binned on the fine grid, its ranks at the truths must be
  // uniform. 2000 truths: the chi-square of 10 bins stays below its 99.9% point (27.9).
  const FineGrid fine = FineGrid::over(UniformPrior(0.5, 0.6, 0.2, 0.8), 0.005);
  std::mt19937_64 generator(11);
  const UniformPrior prior(0.5, 0.6, 0.2, 0.8);
  std::vector<CalibrationRow> rows;
  for (const FieldParameters& truth : prior.sample(2000, generator)) {
    const double u1 = 1.0 - static_cast<double>(generator() >> 11) * 0x1p-53;
    const double u2 = static_cast<double>(generator() >> 11) * 0x1p-53;
    const double x =
        truth.alpha + 0.05 * std::sqrt(-2 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    covariance(0, 0) = 1.0;  // flat in sigma
    covariance(1, 1) = 0.05 * 0.05;
    const GridMass mass = mass_of_normal(Eigen::Vector2d(0.55, x), covariance, fine);
    rows.push_back(calibration_of("toy", "exact", mass, fine, truth, {0.55, x}, nullptr));
  }
  const CalibrationSummary summary = summarize_calibration(rows);
  EXPECT_LT(summary.chi_square_alpha, 27.9);
  EXPECT_NEAR(summary.coverage90.share, 0.9, 0.03);
  EXPECT_NEAR(summary.coverage50.share, 0.5, 0.04);
  const Proportion p = wilson_interval(45, 100);
  EXPECT_NEAR(p.low, 0.3561, 1e-3);
  EXPECT_NEAR(p.high, 0.5475, 1e-3);
}

TEST(CalibrationSummary, GridDistancesAndErrorsOverRuns) {
  std::vector<CalibrationRow> rows(2);
  rows[0].grid_distance = 3.0;
  rows[1].grid_distance = 4.0;
  rows[0].truth = {0.5, 0.5};
  rows[1].truth = {0.5, 0.5};
  rows[0].estimate = {0.6, 0.5};
  rows[1].estimate = {0.2, 0.5};
  rows[0].covered50 = Measured::of(1.0);
  rows[1].covered50 = Measured::missing("no credible set");
  const CalibrationSummary summary = summarize_calibration(rows);
  EXPECT_EQ(summary.runs, 2);
  EXPECT_DOUBLE_EQ(summary.median_grid_distance, 3.5);
  EXPECT_DOUBLE_EQ(summary.rms_grid_distance, std::sqrt(12.5));
  EXPECT_NEAR(summary.bias_sigma, -0.1, 1e-15);
  EXPECT_NEAR(summary.rmse_sigma, std::sqrt(0.05), 1e-15);
  EXPECT_EQ(summary.coverage50.total, 1);  // only the run with a credible set
  EXPECT_EQ(summary.coverage50.count, 1);
}

// A sigma the likelihood does not identify is n/a: left out of the sigma errors (not counted as
// a failure), kept in the alpha errors, and written and read back as n/a.
TEST(CalibrationSummary, AnUnidentifiedSigmaIsLeftOutOfTheSigmaErrorsOnly) {
  std::vector<CalibrationRow> rows(3);
  for (CalibrationRow& row : rows) row.truth = {0.5, 0.5};
  rows[0].estimate = {0.6, 0.4};
  rows[1].estimate = {0.4, 0.5};
  rows[2].estimate = {std::numeric_limits<double>::quiet_NaN(), 0.3};
  const CalibrationSummary summary = summarize_calibration(rows);
  EXPECT_EQ(summary.runs, 3);
  EXPECT_EQ(summary.sigma_estimates, 2);
  EXPECT_EQ(summary.alpha_estimates, 3);
  EXPECT_NEAR(summary.bias_sigma, 0.0, 1e-15);
  EXPECT_NEAR(summary.rmse_sigma, 0.1, 1e-15);
  EXPECT_NEAR(summary.bias_alpha, -0.1, 1e-15);

  abcirl::testing::TemporaryFolder folder;
  const std::filesystem::path path = folder.path() / "calibration.csv";
  {
    std::ofstream out(path);
    rows[2].method = "mle";
    rows[2].posterior = "wald";
    rows[2].covered50 = rows[2].covered90 = Measured::missing("sigma not identified");
    rows[2].rank_sigma = rows[2].rank_alpha = Measured::missing("sigma not identified");
    rows[2].w1_sigma = rows[2].w1_alpha = rows[2].kl = Measured::missing("sigma not identified");
    write_calibration_table(out, RunLabel{"calibration", "lmdp-1", "1"}, {rows[2]}, true);
  }
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(",n/a,0.3,n/a,"), std::string::npos) << text;
  const std::vector<CalibrationRecord> back = read_calibration_table(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(std::isnan(back[0].row.estimate.sigma));
  EXPECT_EQ(back[0].row.estimate.alpha, 0.3);
}

}  // namespace
}  // namespace abcirl

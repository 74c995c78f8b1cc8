#include <gtest/gtest.h>

#include <abcirl/analysis/estimate_errors.h>

namespace abcirl {
namespace {

EstimateRecord fit(std::optional<double> sigma, double alpha, bool identified = true) {
  EstimateRecord row;
  row.sigma = sigma;
  row.alpha = alpha;
  row.true_sigma = 0.5;
  row.true_alpha = 0.5;
  row.sigma_identified = identified;
  return row;
}

TEST(EstimateErrors, LeavesOutMissingAndUnidentifiedFitsAndCountsRunsWithinACell) {
  EstimateRecord no_truth = fit(0.5, 0.5);
  no_truth.true_alpha = std::nullopt;
  const std::vector<EstimateRecord> rows = {fit(0.6, 0.45), fit(0.8, 0.5), fit(std::nullopt, 0.5),
                                            fit(0.5, 0.5, false), no_truth};
  std::vector<const EstimateRecord*> pointers;
  for (const EstimateRecord& row : rows) pointers.push_back(&row);
  const EstimateErrors errors = estimate_errors(pointers);
  EXPECT_EQ(errors.sigma, (std::vector<double>{0.6, 0.8, 0.5}));
  ASSERT_EQ(errors.sigma_error.size(), 2u);
  EXPECT_NEAR(errors.sigma_error[0], 0.1, 1e-15);
  EXPECT_NEAR(errors.sigma_error[1], 0.3, 1e-15);
  EXPECT_NEAR(errors.alpha_error[0], 0.05, 1e-15);
  EXPECT_EQ(errors.within_cell, 1);  // 0.1 away counts, 0.3 does not
}

}  // namespace
}  // namespace abcirl

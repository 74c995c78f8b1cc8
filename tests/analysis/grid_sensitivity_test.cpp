#include <gtest/gtest.h>

#include "method_fixtures.h"
#include <abcirl/analysis/grid_sensitivity.h>
#include <abcirl/analysis/result_groups.h>

namespace abcirl {
namespace {

R2Record r2_row(int ai, long long set, double r2) {
  R2Record row;
  row.ai = ai;
  row.set = set;
  row.method = "grid/e";
  row.subset = "primary";
  row.predictor = kMainPredictor;
  row.r2 = r2;
  return row;
}

EstimateRecord alpha_row(long long set, const std::string& method, double alpha) {
  EstimateRecord row;
  row.ai = 2;
  row.set = set;
  row.method = method;
  row.subset = "all";
  row.alpha = alpha;
  return row;
}

TEST(GridSensitivity, ComparesTheGridsOnTheFineGridsSetsOnly) {
  ExperimentResults study;
  study.ais = {1, 2};
  // Set 9 is not in the fine-grid run: left out of every median.
  study.r2 = {r2_row(1, 1, 0.5), r2_row(2, 1, 0.1), r2_row(2, 9, -5.0)};
  study.estimates = {alpha_row(1, "grid/e", 0.95), alpha_row(9, "grid/e", 0.5),
                     alpha_row(1, "likelihood", 0.7)};
  // The grid scheme is read from the methods' descriptions.
  MethodDescription grid = testing::bare_method("grid");
  grid.label = "grid/e";
  study.method_descriptions = {grid, testing::bare_method("likelihood")};
  const GridSensitivity grids =
      compare_grids(study, {r2_row(1, 1, 0.3), r2_row(2, 1, 0.4)}, {alpha_row(1, "grid/e", 0.97)});
  EXPECT_EQ(grids.subset, "primary");
  EXPECT_EQ(grids.sets, std::vector<long long>{1});
  EXPECT_EQ(grids.methods, std::vector<std::string>{"grid/e"});
  ASSERT_EQ(grids.medians.size(), 2u);
  EXPECT_EQ(grids.medians[1].ai, 2);
  EXPECT_EQ(grids.medians[1].study, 0.1);
  EXPECT_EQ(grids.medians[1].fine, 0.4);
  EXPECT_EQ(grids.compared, 1);
  EXPECT_EQ(grids.ai2_lowest_study, 1);
  EXPECT_EQ(grids.ai2_lowest_fine, 0);
  ASSERT_TRUE(grids.median_study && grids.median_fine);
  EXPECT_DOUBLE_EQ(*grids.median_study, 0.3);
  EXPECT_DOUBLE_EQ(*grids.median_fine, 0.35);
  EXPECT_EQ(grids.ai2_alpha_study, 0.95);
  EXPECT_EQ(grids.ai2_alpha_fine, 0.97);
}

}  // namespace
}  // namespace abcirl

#include <gtest/gtest.h>

#include <abcirl/analysis/grid_extent.h>

namespace abcirl {
namespace {

TEST(GridExtent, TruthsAboveTheLargestAlphaOnceEach) {
  ResultSet results;
  ExperimentResults first, second;
  first.name = "experiment1";
  second.name = "experiment2";
  second.secondary_alpha = 1.0;
  SnapshotRecord cell;
  cell.sigma = 0.5;
  cell.alpha = 0.95;
  SnapshotRecord other = cell;
  other.sigma = 0.9;
  other.alpha = 0.05;
  first.snapshots = {cell, other};
  for (ExperimentResults* experiment : {&first, &second}) {
    RunRecord inside, above;
    inside.ai = 1;
    inside.alpha = 0.95;  // the largest cell: on the grid
    above.ai = 2;
    above.alpha = 0.98;
    experiment->runs = {inside, above, above};
  }
  results.experiments = {first, second};
  const GridValues values = grid_values(results);
  EXPECT_EQ(values.sigmas, (std::vector<double>{0.5, 0.9}));
  EXPECT_EQ(values.alphas, (std::vector<double>{0.05, 0.95}));
  const GridExtent extent = grid_extent(results);
  EXPECT_TRUE(extent.known);
  EXPECT_DOUBLE_EQ(extent.max_sigma, 0.9);
  EXPECT_DOUBLE_EQ(extent.max_alpha, 0.95);
  const std::vector<TruthAboveGrid> above = truths_above_grid(results, extent);
  ASSERT_EQ(above.size(), 2u);
  EXPECT_EQ(above[0].ai, 2);
  EXPECT_TRUE(above[0].experiment.empty());
  EXPECT_DOUBLE_EQ(above[0].alpha, 0.98);
  EXPECT_EQ(above[1].ai, 0);
  EXPECT_EQ(above[1].experiment, "experiment2");
  EXPECT_DOUBLE_EQ(above[1].alpha, 1.0);
  // Without stored posteriors the grid is unknown and nothing is said to lie above it.
  for (ExperimentResults& experiment : results.experiments) experiment.snapshots.clear();
  EXPECT_FALSE(grid_extent(results).known);
  EXPECT_TRUE(truths_above_grid(results, grid_extent(results)).empty());
}

}  // namespace
}  // namespace abcirl

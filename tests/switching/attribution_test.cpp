#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <abcirl/switching/attribution.h>

namespace abcirl {
namespace {

TEST(Auroc, CountsPairsAndHalvesTies) {
  Eigen::VectorXd scores(4);
  scores << 0.1, 0.4, 0.35, 0.8;
  // Positives 0.4, 0.8; negatives 0.1, 0.35: every pair ordered: 1.
  EXPECT_DOUBLE_EQ(auroc(scores, {false, true, false, true}), 1.0);
  // Positives 0.1, 0.8 against 0.4, 0.35: 2 of 4 pairs.
  EXPECT_DOUBLE_EQ(auroc(scores, {true, false, false, true}), 0.5);
  Eigen::VectorXd tied = Eigen::VectorXd::Constant(4, 0.3);
  EXPECT_DOUBLE_EQ(auroc(tied, {true, false, false, true}), 0.5);
  EXPECT_TRUE(std::isnan(auroc(scores, {false, false, false, false})));
}

TEST(SegmentationScore, F1AndOnsetError) {
  const std::vector<bool> truth = {false, true, true, false, false, false, true, true, false};
  const std::vector<bool> predicted = {false, false, true, true, false, false, true, false, false};
  const SegmentationScore score = score_segmentation(predicted, truth);
  EXPECT_DOUBLE_EQ(score.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(score.recall, 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(score.f1, 2.0 * (2.0 / 3.0) * 0.5 / (2.0 / 3.0 + 0.5));
  EXPECT_EQ(score.true_onsets, 2);
  EXPECT_EQ(score.predicted_onsets, 2);
  EXPECT_DOUBLE_EQ(score.onset_error, 0.5);  // onset 1 -> 2 (1 step), onset 6 -> 6 (0)
  EXPECT_DOUBLE_EQ(score.predicted_share, 3.0 / 9.0);
  const SegmentationScore none = score_segmentation(std::vector<bool>(9, false), truth);
  EXPECT_TRUE(std::isnan(none.precision));
  EXPECT_DOUBLE_EQ(none.f1, 0.0);
  EXPECT_TRUE(std::isnan(none.onset_error));
}

}  // namespace
}  // namespace abcirl

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/report/calibration_section.h>

namespace abcirl::report {
namespace {

using ::testing::HasSubstr;

constexpr const char* kHeader =
    "experiment,ai,set,method,posterior,true_sigma,true_alpha,grid_distance,estimate_sigma,"
    "estimate_alpha,covered50,covered90,rank_sigma,rank_alpha,w1_sigma,w1_alpha,kl,width90_sigma,"
    "width90_alpha,note\n";

// A calibration folder with four APF runs of one method: estimates 0.1 above the truth in
// sigma, the 50% set covering three of them, the 90% set all four.
ResultSet calibration_results(const std::filesystem::path& root) {
  std::string table = kHeader;
  const char* covered50[] = {"1", "0", "1", "1"};
  const char* ranks[] = {"0.05", "0.35", "0.55", "0.95"};
  for (int k = 0; k < 4; ++k) {
    table += "cal,apf-" + std::to_string(k + 1) +
             ",1,grid/exponential:gamma=10,product,0.5,0.5,"
             "0.05,0.6,0.5," +
             covered50[k] + ",1," + ranks[k] + "," + ranks[k] + ",0.01,0.02,1.5,0.2,0.1,\n";
  }
  write_file_atomically(root / "cal" / "calibration.csv", table);
  write_file_atomically(root / "cal" / "experiment.json", R"({"kind": "calibration"})");
  ResultSet results;
  results.root = root;
  return results;
}

TEST(CalibrationSection, SummarisesCoverageBiasAndRanksPerDemonstrator) {
  testing::TemporaryFolder folder;
  const ResultSet results = calibration_results(folder.path());
  const std::string text = calibration_section(results, {});
  EXPECT_THAT(text, HasSubstr("## 8. Calibration and off-grid truths"));
  EXPECT_THAT(text, HasSubstr("#### APF controller"));
  // bias sigma 0.100, RMSE 0.100, bias alpha 0; coverage 3 of 4 and 4 of 4.
  EXPECT_THAT(text,
              HasSubstr("| `grid/exponential:gamma=10` | 4 | 0.100 | 0.000 | 0.100 | 0.000 | 75%"));
  EXPECT_THAT(text, HasSubstr("| 100% ["));
  // Ranks in bins 0, 3, 5 and 9 of 10: chi-square (4 x 0.6^2 + 6 x 0.4^2) / 0.4 = 6.
  EXPECT_THAT(text, HasSubstr("| 6.0 | 6.0 | 0.010 | 0.020 | 1.50 |"));
  const std::optional<Figure> figure = calibration_figure(results);
  ASSERT_TRUE(figure.has_value());
  EXPECT_EQ(figure->name, "fig12-calibration-ranks");
  EXPECT_FALSE(figure->data.empty());
}

TEST(CalibrationSection, NothingWithoutCalibrationOrSensitivityFolders) {
  testing::TemporaryFolder folder;
  ResultSet results;
  results.root = folder.path();
  EXPECT_EQ(calibration_section(results, {}), "");
  EXPECT_FALSE(calibration_figure(results).has_value());
}

}  // namespace
}  // namespace abcirl::report

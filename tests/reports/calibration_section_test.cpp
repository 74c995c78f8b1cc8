#include <algorithm>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/hash.h>
#include <abcirl/report/calibration_section.h>

namespace abcirl::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string header() {
  std::ostringstream text;
  text << "experiment,ai,set,method,posterior,true_sigma,true_alpha,grid_distance,estimate_sigma,"
          "estimate_alpha,covered50,covered90,rank_sigma,rank_alpha,w1_sigma,w1_alpha,kl,"
          "truth_level,against";
  for (int k = -10; k <= 2; ++k) text << ",tempered_level_2^" << k;
  text << ",laplace_tv,laplace_mean_sigma,laplace_mean_alpha,laplace_sd_sigma,laplace_sd_alpha,"
          "width90_sigma,width90_alpha,note\n";
  return text.str();
}

// A calibration folder at root/cal holding `table` in one run folder. The report reads it only
// with the checksum its run.json records, and that run.json only with the checksum
// experiment.json records.
void write_calibration_folder(const std::filesystem::path& root, const std::string& table) {
  const std::filesystem::path run = root / "cal" / "runs" / "apf-draw001-set01";
  write_file_atomically(run / "calibration.csv", table);
  const std::string run_sidecar = R"({"run": "apf-draw001-set01", "files": {"calibration.csv": ")" +
                                  fingerprint(table) + R"("}})";
  write_file_atomically(run / "run.json", run_sidecar);
  write_file_atomically(root / "cal" / "experiment.json",
                        R"({"kind": "calibration", "runs": ["apf-draw001-set01"], )"
                        R"("run_sidecars": {"apf-draw001-set01": ")" +
                            fingerprint(run_sidecar) + R"("}})");
}

// A calibration folder with four APF runs of one method: estimates 0.1 above the truth in
// sigma, the 50% set covering three of them, the 90% set all four; tempered levels that grow
// with the temperature (index 10 is temperature 1).
ResultSet calibration_results(const std::filesystem::path& root) {
  std::string table = header();
  const char* covered50[] = {"1", "0", "1", "1"};
  const double levels[] = {0.2, 0.6, 0.3, 0.1};
  const char* ranks[] = {"0.05", "0.35", "0.55", "0.95"};
  std::ostringstream rows;
  for (int k = 0; k < 4; ++k) {
    rows << "cal,apf-" << k + 1 << ",1,grid/exponential:gamma=10,product,0.5,0.5,0.05,0.6,0.5,"
         << covered50[k] << ",1," << ranks[k] << "," << ranks[k] << ",0.01,0.02,1.5," << levels[k]
         << ",reference";
    for (int t = 0; t < 13; ++t) rows << "," << std::min(1.0, levels[k] * (t + 1) / 11.0);
    rows << ",n/a,n/a,n/a,n/a,n/a,0.2,0.1,not checked\n";
  }
  table += rows.str();
  write_calibration_folder(root, table);
  ResultSet results;
  results.root = root;
  return results;
}

TEST(CalibrationSection, SummarisesCoverageBiasAndRanksPerDemonstrator) {
  testing::TemporaryFolder folder;
  const ResultSet results = calibration_results(folder.path());
  std::string appendix;
  const std::string report = calibration_section(results, {}, appendix);
  EXPECT_THAT(report, HasSubstr("## 8. Calibration and off-grid truths"));
  // The report keeps the opening and links the per-demonstrator tables, which the appendix
  // holds under the heading the link names.
  EXPECT_THAT(report, HasSubstr("(APPENDIX.md#calibration-per-demonstrator-cal)"));
  EXPECT_THAT(appendix, HasSubstr("## Calibration per demonstrator: cal\n"));
  EXPECT_THAT(report, Not(HasSubstr("#### Coverage at every level")));
  const std::string& text = appendix;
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
  // The opening reads the coverage curve: truth levels 0.1, 0.2, 0.3, 0.6 cover 0% at 5% and
  // 100% from 65% up, inside the Wilson intervals of 4 runs at every level.
  EXPECT_THAT(report, HasSubstr("Calibrated (the nominal level inside the Wilson 95% interval"));
  EXPECT_THAT(report, HasSubstr("under the apf demonstrator `grid/exponential:gamma=10`"));
  EXPECT_THAT(text, HasSubstr("#### Coverage at every level: APF controller"));
  // A set of level l covers the truths whose level is below l.
  EXPECT_THAT(text,
              HasSubstr("| `grid/exponential:gamma=10` | 4 | 0 | 0 | 25 | 25 | 50 | 50 | 75 |"));
  EXPECT_THAT(text, HasSubstr("Temperature calibration of the product posteriors"));
  EXPECT_THAT(text, HasSubstr("| `grid/exponential:gamma=10` | 2 / 2 |"));
  const std::optional<Figure> curves = calibration_coverage_figure(results);
  ASSERT_TRUE(curves.has_value());
  EXPECT_EQ(curves->name, "fig16-calibration-coverage");
  EXPECT_EQ(curves->data.size(), 2u);  // the band and one method
}

// An `apf-exact` run whose consistent set is empty has no estimate: its row counts the runs
// with a set, and the note on the pooled fits' unidentified sigmas leaves it out.
TEST(CalibrationSection, CountsApfExactRunsWithASetApartFromUnidentifiedSigmas) {
  testing::TemporaryFolder folder;
  const ResultSet results = calibration_results(folder.path());
  const std::string na13 = ",n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a";
  std::string table =
      read_file(folder.path() / "cal" / "runs" / "apf-draw001-set01" / "calibration.csv");
  table += "cal,apf-1,1,apf-exact,exact-apf,0.5,0.5,0.05,0.5,0.5,1,1,0.5,0.5,n/a,n/a,n/a,0.3," +
           na13 + ",n/a,n/a,n/a,n/a,n/a,n/a,n/a,\n";
  table += "cal,apf-2,1,apf-exact,exact-apf,0.5,0.5,0.05,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a,n/a," +
           na13 + ",n/a,n/a,n/a,n/a,n/a,n/a,n/a,empty consistent set\n";
  write_calibration_folder(folder.path(), table);
  std::string appendix;
  const std::string text = calibration_section(results, {}, appendix) + appendix;
  EXPECT_THAT(text, HasSubstr("| `apf-exact` | 2 (1 with a set) |"));
  EXPECT_THAT(text, Not(HasSubstr("with sigma")));
  EXPECT_THAT(text, HasSubstr("its set is empty at that resolution on 1/2 runs"));
}

TEST(CalibrationSection, NothingWithoutCalibrationOrSensitivityFolders) {
  testing::TemporaryFolder folder;
  ResultSet results;
  results.root = folder.path();
  std::string appendix;
  EXPECT_EQ(calibration_section(results, {}, appendix), "");
  EXPECT_EQ(appendix, "");
  EXPECT_FALSE(calibration_figure(results).has_value());
}

}  // namespace
}  // namespace abcirl::report

#include <filesystem>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/analysis/pooled_distributions.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/report/results.h>

namespace abcirl::report {
namespace {

namespace fs = std::filesystem;
using abcirl::testing::TemporaryFolder;

TEST(ReportResults, MethodLabelsSplitIntoSchemeAndKernel) {
  EXPECT_EQ(scheme_of("grid/exponential:gamma=10"), "grid");
  EXPECT_EQ(kernel_of("grid/exponential:gamma=10"), "exponential:gamma=10");
  EXPECT_EQ(scheme_of("windowed:w=5/gaussian"), "windowed:w=5");
  EXPECT_EQ(kernel_of("windowed:w=5/gaussian"), "gaussian");
  EXPECT_EQ(scheme_of("likelihood"), "likelihood");
  EXPECT_EQ(kernel_of("likelihood"), "");
}

TEST(ReportResults, RunFoldersAndNaturalOrder) {
  EXPECT_EQ(run_folder_name(1, 1), "ai1-set01");
  EXPECT_EQ(run_folder_name(4, 10), "ai4-set10");
  EXPECT_TRUE(natural_less("experiment2", "experiment10"));
  EXPECT_FALSE(natural_less("experiment10", "experiment2"));
  EXPECT_TRUE(natural_less("experiment1", "experiment1b"));
  EXPECT_FALSE(natural_less("a", "a"));
}

TEST(ReportResults, EpsilonSummaries) {
  std::vector<double> p(181, 0.0);
  p[0] = 0.5;
  p[2] = 0.25;
  p[180] = 0.25;
  const EpsilonSummary summary = summarize_epsilon(p);
  EXPECT_DOUBLE_EQ(summary.p0, 0.5);
  EXPECT_DOUBLE_EQ(summary.p_le2, 0.75);
  EXPECT_DOUBLE_EQ(summary.p_gt90, 0.25);
  EXPECT_DOUBLE_EQ(summary.mean, 0.5 + 45.0);
}

TEST(ReportResults, MissingFolderIsAnInputErrorNamingIt) {
  const TemporaryFolder folder;
  const fs::path missing = folder.path() / "no-such-results";
  try {
    load_results(missing);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(missing.string()), std::string::npos) << error.what();
  }
}

TEST(ReportResults, FolderWithoutExperimentsIsAnInputError) {
  const TemporaryFolder folder;
  fs::create_directories(folder.path() / "report" / "figures");  // e.g. a report written inside
  EXPECT_THROW(load_results(folder.path()), InputError);
}

TEST(ReportResults, UnassembledExperimentFolderIsAnInputError) {
  const TemporaryFolder folder;
  write_file_atomically(folder.path() / "experiment1" / "runs.csv", "experiment,ai\n");
  try {
    load_results(folder.path());
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("experiment.json"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace abcirl::report

#include <filesystem>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/results/load_results.h>
#include <abcirl/results/naming.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using abcirl::testing::TemporaryFolder;

TEST(ReportResults, RunFoldersAndNaturalOrder) {
  EXPECT_EQ(run_folder_name(1, 1), "ai1-set01");
  EXPECT_EQ(run_folder_name(4, 10), "ai4-set10");
  EXPECT_TRUE(natural_less("experiment2", "experiment10"));
  EXPECT_FALSE(natural_less("experiment10", "experiment2"));
  EXPECT_TRUE(natural_less("experiment1", "experiment1b"));
  EXPECT_FALSE(natural_less("a", "a"));
}

TEST(ReportResults, MissingFolderIsAnInputErrorNamingIt) {
  const TemporaryFolder folder;
  const fs::path missing = folder.path() / "no-such-results";
  const std::string message = testing::input_error_of([&] { load_results(missing); });
  EXPECT_NE(message.find(missing.string()), std::string::npos) << message;
}

TEST(ReportResults, FolderWithoutExperimentsIsAnInputError) {
  const TemporaryFolder folder;
  fs::create_directories(folder.path() / "report" / "figures");  // e.g. a report written inside
  EXPECT_THROW(load_results(folder.path()), InputError);
}

TEST(ReportResults, UnassembledExperimentFolderIsAnInputError) {
  const TemporaryFolder folder;
  write_file_atomically(folder.path() / "experiment1" / "runs.csv", "experiment,ai\n");
  const std::string message = testing::input_error_of([&] { load_results(folder.path()); });
  EXPECT_NE(message.find("experiment.json"), std::string::npos) << message;
}

}  // namespace
}  // namespace abcirl

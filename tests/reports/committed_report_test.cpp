// The committed reports/REPORT.md must come from tables produced by the committed code: the
// source fingerprint it records equals the one this build computes from the sources.
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/version.h>

namespace abcirl::report {
namespace {

TEST(ReportCommitted, RecordsTheSourceFingerprintOfThisBuild) {
  const std::filesystem::path report =
      std::filesystem::path(ABCIRL_SOURCE_DIR) / "reports" / "REPORT.md";
  if (!std::filesystem::exists(report)) {
    GTEST_SKIP() << report.string()
                 << " does not exist yet; generate it with `bash scripts/reproduce.sh`";
  }
  const std::string text = read_file(report);
  std::smatch match;
  ASSERT_TRUE(
      std::regex_search(text, match, std::regex(R"((^|\n)source fingerprint: ([0-9a-f]{16})\n)")))
      << report.string() << " has no 'source fingerprint: <16 hex digits>' line";
  EXPECT_EQ(match[2].str(), std::string(source_fingerprint()))
      << report.string() << " was generated from tables of other code; rerun "
      << "`bash scripts/reproduce.sh` and commit reports/";
}

}  // namespace
}  // namespace abcirl::report

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Every entry under `folder`, by file name: what a reader listing the folder would see.
std::vector<std::string> names_in(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    names.push_back(fs::relative(entry.path(), folder).string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

void write_plain(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

TEST(AtomicFile, LeavesNothingWhenNotCommitted) {
  testing::TemporaryFolder folder;
  const fs::path path = folder.path() / "table.csv";
  {
    AtomicFile file(path);
    file.stream() << "a,b\n1,2\n";
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(names_in(folder.path()).empty());
}

TEST(AtomicFile, CommitWritesTheWholeTextAndNoTemporaryRemains) {
  testing::TemporaryFolder folder;
  const fs::path path = folder.path() / "deep" / "er" / "table.csv";  // parents are created
  std::string text = "a,b\n";
  for (int k = 0; k < 10000; ++k) text += std::to_string(k) + "," + std::to_string(k * k) + "\n";
  AtomicFile file(path);
  file.stream() << text;
  EXPECT_FALSE(fs::exists(path));  // nothing under the final name before commit()
  file.commit();
  EXPECT_EQ(read_file(path), text);
  EXPECT_THAT(names_in(folder.path()),
              ::testing::ElementsAre("deep", "deep/er", "deep/er/table.csv"));
}

TEST(AtomicFile, ExistingFileIsIntactUntilCommitAndIntactWhenAWriteIsAbandoned) {
  testing::TemporaryFolder folder;
  const fs::path path = folder.path() / "run.json";
  write_plain(path, "old\n");
  try {
    AtomicFile file(path);
    file.stream() << "new, but never finished";
    EXPECT_EQ(read_file(path), "old\n");    // readers still see the old text mid-write
    throw std::runtime_error("abandoned");  // as an exception or an interrupt would
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read_file(path), "old\n");
  EXPECT_THAT(names_in(folder.path()), ::testing::ElementsAre("run.json"));
}

TEST(AtomicFile, CommitReplacesTheFileRatherThanRewritingItInPlace) {
  testing::TemporaryFolder folder;
  const fs::path path = folder.path() / "r2.csv";
  write_plain(path, "old text\n");
  // A reader that opened the old file before the commit keeps reading the old text to its end:
  // the new file is a different file renamed over the name, never the old one truncated.
  std::ifstream reader(path, std::ios::binary);
  ASSERT_TRUE(reader);
  write_file_atomically(path, "new text, longer than the old one\n");
  const std::string seen((std::istreambuf_iterator<char>(reader)),
                         std::istreambuf_iterator<char>());
  EXPECT_EQ(seen, "old text\n");
  EXPECT_EQ(read_file(path), "new text, longer than the old one\n");
  EXPECT_THAT(names_in(folder.path()), ::testing::ElementsAre("r2.csv"));
}

TEST(AtomicFile, AFailedCommitThrowsAndLeavesNoTemporary) {
  testing::TemporaryFolder folder;
  const fs::path path = folder.path() / "occupied";
  fs::create_directories(path / "not-empty");  // a folder cannot be replaced by a file
  {
    AtomicFile file(path);
    file.stream() << "text";
    EXPECT_THROW(file.commit(), std::runtime_error);
  }
  EXPECT_THAT(names_in(folder.path()), ::testing::ElementsAre("occupied", "occupied/not-empty"));
}

TEST(AtomicFile, CommittingTwiceIsALogicError) {
  testing::TemporaryFolder folder;
  AtomicFile file(folder.path() / "once.txt");
  file.commit();
  EXPECT_THROW(file.commit(), std::logic_error);
}

TEST(AtomicFile, PartialNamesAreRecognised) {
  EXPECT_TRUE(is_partial_file("results/x/r2.csv.partial-123"));
  EXPECT_TRUE(is_partial_file("results/x/runs/ai1-set01.partial-77"));
  EXPECT_FALSE(is_partial_file("results/x/r2.csv"));
  EXPECT_FALSE(is_partial_file("results/x.partial-1/r2.csv"));  // only the name itself counts
}

// The writer's host and pid come back from a temporary's name, host names with dashes
// included; the older form without a host has an empty host.
TEST(AtomicFile, PartialNamesTellTheirWriter) {
  const std::string suffix = partial_suffix();
  EXPECT_EQ(suffix, ".partial-" + host_name() + "-" + std::to_string(::getpid()));
  const std::optional<PartialWriter> own = partial_writer("r2.csv" + suffix);
  ASSERT_TRUE(own.has_value());
  EXPECT_EQ(own->host, host_name());
  EXPECT_EQ(own->pid, ::getpid());
  const std::optional<PartialWriter> dashed =
      partial_writer("runs/ai1-set01" + partial_suffix("node-12.cluster", 4711));
  ASSERT_TRUE(dashed.has_value());
  EXPECT_EQ(dashed->host, "node-12.cluster");
  EXPECT_EQ(dashed->pid, 4711);
  const std::optional<PartialWriter> old = partial_writer("r2.csv.partial-99");
  ASSERT_TRUE(old.has_value());
  EXPECT_EQ(old->host, "");
  EXPECT_EQ(old->pid, 99);
  EXPECT_FALSE(partial_writer("r2.csv").has_value());
  EXPECT_FALSE(partial_writer("r2.csv.partial-host-x1").has_value());
  EXPECT_FALSE(partial_writer("r2.csv.partial-host-0").has_value());
  EXPECT_TRUE(is_partial_file("r2.csv" + suffix));
}

TEST(ReadFile, AMissingFileIsAnInputErrorNamingIt) {
  testing::TemporaryFolder folder;
  const fs::path path = folder.path() / "missing.json";
  EXPECT_THAT(testing::input_error_of([&] { read_file(path); }), HasSubstr(path.string()));
}

// Item: a config, trajectory or table that was a link to /dev/zero was read forever, and a FIFO
// in its place hung the reader.
TEST(ReadFile, DevicesFifosAndFoldersAreRefusedAtOnceAndSizesBoundedWhileReading) {
  testing::TemporaryFolder folder;
  const fs::path zero = folder.path() / "r2.csv";
  fs::create_symlink("/dev/zero", zero);
  EXPECT_THAT(testing::input_error_of([&] { read_file(zero); }),
              HasSubstr(zero.string() + ": a character device: expected a regular file"));
  const fs::path fifo = folder.path() / "config.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(testing::input_error_of([&] { read_file(fifo); }),
              HasSubstr("a FIFO (named pipe): expected a regular file"));
  EXPECT_THAT(testing::input_error_of([&] { read_file(folder.path()); }), HasSubstr("a folder"));
  const fs::path big = folder.path() / "big.csv";
  write_plain(big, std::string(5000, 'x'));
  EXPECT_EQ(read_file(big, 5000).size(), 5000u);
  EXPECT_THAT(testing::input_error_of([&] { read_file(big, 4999); }),
              HasSubstr("more than 4999 bytes: expected at most 4999 bytes"));
}

// A killed writer's temporaries go; a live one's, and a user's files, stay.
TEST(ReadFile, StaleTemporariesAreThoseOfWritersThatNoLongerRun) {
  testing::TemporaryFolder folder;
  const pid_t dead = [] {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    int status = 0;
    ::waitpid(child, &status, 0);
    return child;
  }();
  write_plain(folder.path() / ("a" + partial_suffix(host_name(), dead)), "x");
  write_plain(folder.path() / ("b" + partial_suffix()), "x");
  write_plain(folder.path() / "mine.txt", "x");
  remove_stale_partials(folder.path());
  EXPECT_EQ(names_in(folder.path()),
            (std::vector<std::string>{"b" + partial_suffix(), "mine.txt"}));
}

}  // namespace
}  // namespace abcirl

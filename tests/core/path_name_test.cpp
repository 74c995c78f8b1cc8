#include <cerrno>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/folder_lock.h>
#include <abcirl/core/path_name.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(PathName, NamesThatCouldLeaveTheirFolderOrBreakARowAreRefused) {
  for (const std::string& bad : std::vector<std::string>{
           "", ".", "..", "...", ".hidden", "-flag", "a/b", "a\\b", "a,b", "a\nb", "a b", "a\"b",
           "caf\xc3\xa9", "r2.csv.partial-1", std::string(kMaxPathNameBytes + 1, 'x')}) {
    EXPECT_TRUE(path_name_problem(bad).has_value()) << bad;
  }
  for (const std::string& good :
       std::vector<std::string>{"p7", "ai1-set01", "participant_7.session-2", "_x",
                                std::string(kMaxPathNameBytes, 'x')}) {
    EXPECT_FALSE(path_name_problem(good).has_value()) << good << ": " << *path_name_problem(good);
  }
}

TEST(PathName, TheMessageNamesTheKeyShowsControlBytesAndCutsLongNames) {
  EXPECT_THAT(testing::input_error_of([] { require_path_name("a\nb", "c.json", "name"); }),
              HasSubstr("c.json: 'name' = 'a\\x0ab': holds a control"));
  const std::string long_name =
      testing::input_error_of([] { require_path_name(std::string(300, 'y'), "", "name"); });
  EXPECT_THAT(long_name, HasSubstr("... (300 bytes)"));
  EXPECT_THAT(long_name, HasSubstr("300 bytes: expected a name of 1 to 100"));
}

// Files that must change together: when one cannot be written, none changes.
TEST(CommitTogether, AFailureWhileStagingLeavesEveryFileAsItWas) {
  testing::TemporaryFolder folder;
  write_file_atomically(folder.path() / "a.txt", "old a");
  write_file_atomically(folder.path() / "blocker", "a file where a folder is needed");
  AtomicFile a(folder.path() / "a.txt");
  a.stream() << "new a";
  AtomicFile b(folder.path() / "blocker" / "b.txt");
  b.stream() << "new b";
  EXPECT_THROW(commit_together({&a, &b}), fs::filesystem_error);
  EXPECT_EQ(read_file(folder.path() / "a.txt"), "old a");
}

TEST(FolderLock, AnExclusiveLockExcludesEveryOtherAndSharedLocksShare) {
  testing::TemporaryFolder folder;
  {
    const FolderLock first(folder.path(), FolderLock::Mode::kShared);
    EXPECT_NO_THROW(FolderLock(folder.path(), FolderLock::Mode::kShared));
    EXPECT_THROW(FolderLock(folder.path(), FolderLock::Mode::kExclusive), UsageError);
  }
  const FolderLock exclusive(folder.path(), FolderLock::Mode::kExclusive);
  EXPECT_THROW(FolderLock(folder.path(), FolderLock::Mode::kShared), UsageError);
  EXPECT_THROW(FolderLock(folder.path() / "missing", FolderLock::Mode::kShared),
               fs::filesystem_error);
}

// Filesystem problems are the user's to act on: exit 2 with the path and the system's reason,
// not "internal error: filesystem error" (exit 1).
TEST(RunCommand, FilesystemErrorsExitWithTwoNamingThePathAndTheReason) {
  testing::TemporaryFolder folder;
  write_file_atomically(folder.path() / "file", "x");
  ::testing::internal::CaptureStderr();
  const int code = run_command("tool", [&] {
    write_file_atomically(folder.path() / "file" / "r2.csv", "text");
    return 0;
  });
  const std::string message = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 2);
  EXPECT_THAT(message, HasSubstr((folder.path() / "file").string()));
  EXPECT_THAT(message, HasSubstr("Not a directory"));
  EXPECT_THAT(message, ::testing::Not(HasSubstr("internal error")));
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_command("tool", []() -> int { throw UsageError("--shard = '0/1'"); }), 2);
  ::testing::internal::GetCapturedStderr();
}

}  // namespace
}  // namespace abcirl

// The record of the files abcirl wrote (core/ownership.h): it vouches only for the bytes it
// recorded, and only when it is abcirl's own, unedited.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/ownership.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(OwnershipRecord, VouchesForTheRecordedBytesOnly) {
  testing::TemporaryFolder folder;
  OwnershipRecord record;
  record.add("r2.csv", "old\n");
  record.add("r2.csv", "new\n");
  record.write(folder.path() / ".record");
  const std::optional<OwnershipRecord> read = OwnershipRecord::read(folder.path() / ".record");
  ASSERT_TRUE(read.has_value());
  EXPECT_TRUE(read->owns("r2.csv", "old\n"));
  EXPECT_TRUE(read->owns("r2.csv", "new\n"));
  EXPECT_FALSE(read->owns("r2.csv", "edited\n"));
  EXPECT_FALSE(read->owns("notes.md", "old\n"));
  EXPECT_EQ(read->text(), record.text());
  EXPECT_FALSE(OwnershipRecord::read(folder.path() / "missing").has_value());

  write_file_atomically(folder.path() / "r2.csv", "edited\n");
  write_file_atomically(folder.path() / "notes.md", "mine\n");
  EXPECT_THAT(foreign_file_problem(folder.path(), &*read, "r2.csv").value_or(""),
              HasSubstr("changed since abcirl wrote it"));
  EXPECT_THAT(foreign_file_problem(folder.path(), &*read, "notes.md").value_or(""),
              HasSubstr("abcirl did not write it"));
  EXPECT_THAT(foreign_file_problem(folder.path(), nullptr, "notes.md").value_or(""),
              HasSubstr("its record is missing"));
  EXPECT_FALSE(foreign_file_problem(folder.path(), &*read, "absent.csv").has_value());
  write_file_atomically(folder.path() / "r2.csv", "new\n");
  EXPECT_FALSE(foreign_file_problem(folder.path(), &*read, "r2.csv").has_value());
}

TEST(OwnershipRecord, AnEditedOrHandWrittenRecordIsRefused) {
  testing::TemporaryFolder folder;
  OwnershipRecord record;
  record.add("REPORT.md", "report\n");
  const std::string text = record.text();
  const fs::path path = folder.path() / ".record";
  write_file_atomically(path, text + "0123456789abcdef notes.md\n");
  EXPECT_THAT(testing::input_error_of([&] { OwnershipRecord::read(path); }),
              HasSubstr("its checksum does not match its lines"));
  write_file_atomically(path, text.substr(0, text.find("end ")));
  EXPECT_THAT(testing::input_error_of([&] { OwnershipRecord::read(path); }),
              HasSubstr("no end line"));
  write_file_atomically(path, testing::replace_first(text, "REPORT.md", "notes.md"));
  EXPECT_THAT(testing::input_error_of([&] { OwnershipRecord::read(path); }),
              HasSubstr("its checksum does not match its lines"));
  write_file_atomically(path, "notes.md\n");
  EXPECT_THROW(OwnershipRecord::read(path), InputError);
}

}  // namespace
}  // namespace abcirl

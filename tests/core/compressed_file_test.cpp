#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::input_error_of;

// A table of `rows` rows whose text repeats, as the per-step tables' does.
std::string table_text(int rows) {
  std::string text = "t,x,controller\n";
  for (int t = 0; t < rows; ++t) {
    text += std::to_string(t) + "," + std::to_string(t % 97) + ".25," +
            (t % 5 == 0 ? "secondary" : "primary") + "\n";
  }
  return text;
}

TEST(CompressedFile, AnEmptyTextAndAHeaderOnlyTableRoundTrip) {
  testing::TemporaryFolder folder;
  const fs::path empty = folder.path() / "empty.csv.zst";
  write_text_atomically(empty, "");
  EXPECT_GT(fs::file_size(empty), 0u);  // a frame, even of nothing
  EXPECT_EQ(read_text(empty), "");
  const fs::path header = folder.path() / "header.csv.zst";
  write_text_atomically(header, "a,b\n");
  const CsvTable table = CsvTable::read(header);
  EXPECT_THAT(table.header(), ::testing::ElementsAre("a", "b"));
  EXPECT_TRUE(table.rows().empty());
}

TEST(CompressedFile, ALargeTableWrittenLineByLineReadsBackAsTheSameBytesEveryWay) {
  testing::TemporaryFolder folder;
  const std::string text = table_text(100000);  // ~2 MB: many of zstd's 128 KiB input blocks
  const fs::path path = folder.path() / "steps.csv.zst";
  {
    std::ofstream file(path, std::ios::binary);
    ZstdOutputStream out(file);
    std::size_t start = 0;
    while (start < text.size()) {
      const std::size_t end = text.find('\n', start) + 1;
      out << std::string_view(text).substr(start, end - start);
      start = end;
    }
    out.finish();
    ASSERT_TRUE(file.good());
  }
  EXPECT_EQ(read_text(path), text);
  EXPECT_LT(fs::file_size(path) * 3, text.size());  // the repetition is what is saved
  // Written line by line or at once, the frame is the same bytes: they depend on the text only.
  EXPECT_EQ(read_file(path), stored_bytes(path, text));
  // A reader that names the plain table reads the compressed one stored for it.
  EXPECT_EQ(CsvTable::read(folder.path() / "steps.csv").rows().size(), 100000u);
  EXPECT_EQ(stored_file(folder.path() / "steps.csv"), path);
}

TEST(CompressedFile, APlainFileIsReadAsItIs) {
  testing::TemporaryFolder folder;
  const fs::path path = folder.path() / "plain.csv";
  write_text_atomically(path, "a\n1\n");
  EXPECT_EQ(read_file(path), "a\n1\n");
  EXPECT_EQ(read_text(path), "a\n1\n");
  EXPECT_EQ(stored_bytes(path, "a\n"), "a\n");
}

TEST(CompressedFile, CorruptTruncatedOrEmptyDataIsAnInputErrorNamingTheFile) {
  testing::TemporaryFolder folder;
  const fs::path path = folder.path() / "epsilon.csv.zst";
  const std::string bytes = stored_bytes(path, table_text(5000));
  std::string corrupt = bytes;
  for (std::size_t k = bytes.size() / 2; k < bytes.size() / 2 + 8; ++k) corrupt[k] ^= 0x5a;
  write_file_atomically(path, corrupt);
  std::string message = input_error_of([&] { CsvTable::read(folder.path() / "epsilon.csv"); });
  EXPECT_THAT(message, HasSubstr(path.string() + ": corrupt zstd data"));

  write_file_atomically(path, bytes.substr(0, bytes.size() - 10));
  message = input_error_of([&] { read_text(path); });
  EXPECT_THAT(message, HasSubstr(path.string() + ": zstd data cut short"));

  write_file_atomically(path, "");
  message = input_error_of([&] { read_text(path); });
  EXPECT_THAT(message, HasSubstr(path.string() + ": zstd data cut short (an empty file)"));

  write_file_atomically(path, "t,x\n1,2\n");  // a plain table under a compressed name
  message = input_error_of([&] { read_text(path); });
  EXPECT_THAT(message, HasSubstr(path.string() + ": corrupt zstd data"));
}

TEST(CompressedFile, ATableLargerThanTheLimitIsRefusedWhileDecompressing) {
  const std::string bytes = stored_bytes("big.csv.zst", std::string(1 << 20, 'a'));
  EXPECT_THAT(input_error_of([&] { decompress(bytes, "big.csv.zst", 1000); }),
              HasSubstr("big.csv.zst: decompresses to more than 1000 bytes"));
}

}  // namespace
}  // namespace abcirl

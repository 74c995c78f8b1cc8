#include <string>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>

namespace abcirl {
namespace {

using ::testing::HasSubstr;
using testing::input_error_of;

std::string parse_error(const std::string& text) {
  return input_error_of([&] { CsvTable::parse(text, "data.csv"); });
}

TEST(CsvTable, ReadsCommentsHeaderAndRowsWithTheirLineNumbers) {
  const CsvTable table = CsvTable::parse("# one\n# two\na,b\r\n1,2\r\n3,4\n", "data.csv");
  EXPECT_THAT(table.comments(), ::testing::ElementsAre(" one", " two"));
  EXPECT_THAT(table.header(), ::testing::ElementsAre("a", "b"));
  ASSERT_EQ(table.rows().size(), 2u);
  EXPECT_EQ(table.rows()[0].line(), 4u);
  EXPECT_EQ(table.rows()[1].text(1), "4");  // CRLF line ends are accepted
  EXPECT_EQ(table.column("b"), 1u);
}

TEST(CsvTable, ABadNumberNamesFileLineColumnNameAndText) {
  const CsvTable table = CsvTable::parse("# c\nx,y,z\n1,2,3\n4,five,6\n", "data.csv");
  const std::string message = input_error_of([&] { table.rows()[1].number(1); });
  EXPECT_THAT(message, HasSubstr("data.csv:4:2"));
  EXPECT_THAT(message, HasSubstr("'y' = 'five'"));
  EXPECT_THAT(message, HasSubstr("a finite number"));
  EXPECT_EQ(table.rows()[0].integer(2), 3);
}

TEST(CsvTable, AConcatenationKeepsEachRowsFileAndLine) {
  std::vector<CsvTable> parts;
  parts.push_back(CsvTable::parse("x,y\n1,2\n", "runs/a/t.csv"));
  parts.push_back(CsvTable::parse("# c\nx,y\n3,4\n5,six\n", "runs/b/t.csv"));
  const CsvTable table = CsvTable::concatenate(std::move(parts), "runs/*/t.csv");
  EXPECT_EQ(table.source(), "runs/*/t.csv");
  EXPECT_THAT(table.header(), ::testing::ElementsAre("x", "y"));
  ASSERT_EQ(table.rows().size(), 3u);
  EXPECT_EQ(table.rows()[1].text(0), "3");
  EXPECT_EQ(table.rows()[2].line(), 4u);
  EXPECT_THAT(input_error_of([&] { table.rows()[2].number(1); }), HasSubstr("runs/b/t.csv:4:2"));
  EXPECT_EQ(table.rows()[0].where(1), "runs/a/t.csv:2:2");
  EXPECT_THAT(input_error_of([&] { table.column("z"); }), HasSubstr("runs/*/t.csv"));
}

TEST(CsvTable, AConcatenationRefusesAPartWithAnotherHeader) {
  std::vector<CsvTable> parts;
  parts.push_back(CsvTable::parse("x,y\n1,2\n", "runs/a/t.csv"));
  parts.push_back(CsvTable::parse("x,z\n3,4\n", "runs/b/t.csv"));
  EXPECT_THAT(input_error_of([&] { CsvTable::concatenate(std::move(parts), "t.csv"); }),
              HasSubstr("runs/b/t.csv:1: header differs from runs/a/t.csv's"));
  const CsvTable empty = CsvTable::concatenate({}, "t.csv");
  EXPECT_TRUE(empty.header().empty());
  EXPECT_TRUE(empty.rows().empty());
}

TEST(CsvTable, NumbersMustBeFiniteDecimalText) {
  const CsvTable table =
      CsvTable::parse("v\ninf\nnan\n-infinity\n1e400\n0x10\n 1\n1 \n--1\n", "data.csv");
  ASSERT_EQ(table.rows().size(), 8u);
  for (const CsvRow& row : table.rows()) {
    EXPECT_THAT(input_error_of([&] { row.number(0); }), HasSubstr("a finite number"))
        << row.text(0);
  }
}

TEST(CsvTable, AcceptedNumberForms) {
  const CsvTable table = CsvTable::parse("v\n+1.5\n-0\n1e-5\n42\n", "data.csv");
  EXPECT_EQ(table.rows()[0].number(0), 1.5);
  EXPECT_EQ(table.rows()[1].number(0), 0.0);
  EXPECT_EQ(table.rows()[2].number(0), 1e-5);
  EXPECT_EQ(table.rows()[3].integer(0), 42);
}

TEST(CsvTable, IntegersRefuseFractionsExponentsAndOverflow) {
  const CsvTable table = CsvTable::parse("n\n1.0\n1e3\n99999999999999999999\n", "data.csv");
  for (const CsvRow& row : table.rows()) {
    const std::string message = input_error_of([&] { row.integer(0); });
    EXPECT_THAT(message, HasSubstr("data.csv:" + std::to_string(row.line()) + ":1"));
    EXPECT_THAT(message, HasSubstr("an integer"));
  }
}

TEST(CsvTable, AWrongFieldCountNamesTheLineAndHintsAtTruncation) {
  EXPECT_THAT(parse_error("a,b,c\n1,2,3\n4,5\n6,7,8\n"),
              HasSubstr("data.csv:3: 2 fields: expected 3"));
  const std::string truncated = parse_error("a,b,c\n1,2,3\n4,5");
  EXPECT_THAT(truncated, HasSubstr("data.csv:3:"));
  EXPECT_THAT(truncated, HasSubstr("truncated"));
}

// What real files hold: a spreadsheet's byte order mark, an editor's blank lines at the end,
// an explicit '+' on an integer.
TEST(CsvTable, AByteOrderMarkTrailingBlankLinesAndAPlusSignAreAccepted) {
  const CsvTable table = CsvTable::parse("\xEF\xBB\xBFheading\n+180\n7\n\n\r\n\n", "data.csv");
  EXPECT_EQ(table.header(), std::vector<std::string>{"heading"});
  ASSERT_EQ(table.rows().size(), 2u);
  EXPECT_EQ(table.rows()[0].integer(0), 180);
  EXPECT_THAT(input_error_of([&] { CsvTable::parse("n\n+-1\n", "d.csv").rows()[0].integer(0); }),
              HasSubstr("an integer"));
  EXPECT_THAT(input_error_of([&] { CsvTable::parse("n\n+\n", "d.csv").rows()[0].integer(0); }),
              HasSubstr("an integer"));
}

// Item: a file saved with a byte order mark twice read as "line 3: 9 fields: expected 1".
TEST(CsvTable, ASecondByteOrderMarkIsNamed) {
  EXPECT_THAT(parse_error("\xEF\xBB\xBF\xEF\xBB\xBFt,x\n0,1\n"),
              HasSubstr("data.csv:1: a second UTF-8 byte order mark"));
}

TEST(CsvTable, BlankLinesEmptyFilesAndBinaryDataAreRefused) {
  EXPECT_THAT(parse_error("a\n1\n\n2\n"), HasSubstr("data.csv:3: blank line"));
  EXPECT_THAT(parse_error(""), HasSubstr("data.csv: empty file"));
  EXPECT_THAT(parse_error("# only a comment\n"), HasSubstr("empty file"));
  EXPECT_THAT(parse_error("\na,b\n"), HasSubstr("data.csv:1: blank line"));
  EXPECT_THAT(parse_error(std::string("a\n1\n2\0\n", 7)), HasSubstr("data.csv:3: binary data"));
}

TEST(CsvTable, HeaderAndColumnErrorsNameTheFile) {
  const CsvTable table = CsvTable::parse("# c\nt,x\n0,1\n", "data.csv");
  EXPECT_THAT(input_error_of([&] {
                table.require_header({"t", "y"});
              }),
              HasSubstr("data.csv:2: header 't,x': expected 't,y'"));
  EXPECT_THAT(input_error_of([&] { table.column("y"); }),
              HasSubstr("data.csv: missing column 'y'"));
}

TEST(CsvTable, LongBadTextIsShortenedInTheMessage) {
  const std::string long_text(500, 'q');
  const CsvTable table = CsvTable::parse("v\n" + long_text + "\n", "data.csv");
  const std::string message = input_error_of([&] { table.rows()[0].number(0); });
  EXPECT_THAT(message, HasSubstr(std::string(40, 'q') + "..."));
  EXPECT_LT(message.size(), 200u);
}

TEST(CsvTable, RowsStillNameTheirFileAfterTheTableIsMoved) {
  CsvTable table = CsvTable::parse("a\nx\n", "moved.csv");
  const CsvTable moved = std::move(table);
  EXPECT_THAT(input_error_of([&] { moved.rows()[0].number(0); }), HasSubstr("moved.csv:2:1"));
}

TEST(CsvTable, ReadNamesAMissingFileAndReadsAnExistingOne) {
  testing::TemporaryFolder folder;
  const auto path = folder.path() / "t.csv";
  EXPECT_THAT(input_error_of([&] { CsvTable::read(path); }), HasSubstr(path.string()));
  write_file_atomically(path, "a,b\n1,2\n");
  const CsvTable table = CsvTable::read(path);
  EXPECT_EQ(table.source(), path.string());
  EXPECT_EQ(table.rows()[0].integer(1), 2);
}

}  // namespace
}  // namespace abcirl

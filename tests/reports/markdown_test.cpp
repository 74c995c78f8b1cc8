#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <abcirl/report/gnuplot.h>
#include <abcirl/report/markdown.h>

namespace abcirl::report {
namespace {

TEST(ReportMarkdown, RendersHeaderSeparatorAndRows) {
  MarkdownTable table({{"AI"}, {"method"}, {"R-squared", Align::kRight}});
  table.add_row({"AI 1", "grid/gaussian", "0.778 [0.702, 0.850]"});
  table.add_row({"AI 2", "likelihood", "n/a"});
  EXPECT_EQ(table.row_count(), 2u);
  EXPECT_EQ(table.render(),
            "| AI | method | R-squared |\n"
            "| --- | --- | ---: |\n"
            "| AI 1 | grid/gaussian | 0.778 [0.702, 0.850] |\n"
            "| AI 2 | likelihood | n/a |\n");
}

TEST(ReportMarkdown, EscapesPipesAndFillsEmptyCells) {
  MarkdownTable table({{"a|b"}, {"c"}});
  table.add_row({"x|y", ""});
  EXPECT_EQ(table.render(), "| a\\|b | c |\n| --- | --- |\n| x\\|y |   |\n");
}

TEST(ReportMarkdown, RejectsRowsOfTheWrongWidth) {
  MarkdownTable table({{"a"}, {"b"}});
  EXPECT_THROW(table.add_row({"only one"}), std::invalid_argument);
  EXPECT_TRUE(table.empty());
}

TEST(ReportMarkdown, FixedFormattingIsStable) {
  EXPECT_EQ(format_fixed(1.23456, 2), "1.23");
  EXPECT_EQ(format_fixed(0.9995, 3), "1.000");
  EXPECT_EQ(format_fixed(-0.0001, 3), "0.000");  // no "-0.000"
  EXPECT_EQ(format_fixed(-0.25, 1), "-0.2");     // round half to even, as to_chars does
  EXPECT_EQ(format_fixed(2000.0, 0), "2000");
  EXPECT_EQ(format_fixed(-1.7013564636832205e24, 3), "-1.70e+24");
  EXPECT_THROW(format_fixed(std::numeric_limits<double>::quiet_NaN(), 3), std::logic_error);
  EXPECT_EQ(format_fixed_or_na(std::nullopt, 3), "n/a");
}

TEST(ReportMarkdown, SummaryRatioAndPercent) {
  Summary summary;
  summary.count = 10;
  summary.median = 0.7781;
  summary.lower_quartile = 0.70249;
  summary.upper_quartile = 0.85;
  EXPECT_EQ(format_summary(summary, 3), "0.778 [0.702, 0.850]");
  EXPECT_EQ(format_summary(std::nullopt, 3), "n/a");
  EXPECT_EQ(format_ratio(7, 10), "7/10");
  EXPECT_EQ(format_percent(0.925, 1), "92.5%");
}

TEST(ReportGnuplot, QuotingAndSvgCheck) {
  EXPECT_EQ(gnuplot_quote("it's"), "'it''s'");
  EXPECT_EQ(shell_quote("a'b"), "'a'\\''b'");
  EXPECT_TRUE(looks_like_svg("<?xml version=\"1.0\"?>\n<svg>\n</svg>\n\n"));
  EXPECT_TRUE(looks_like_svg("<svg></svg>"));
  EXPECT_FALSE(looks_like_svg("<?xml version=\"1.0\"?>\n<svg>\n"));  // truncated
  EXPECT_FALSE(looks_like_svg(""));
}

TEST(ReportGnuplot, PanelGridTilesTheArea) {
  const PanelGrid grid(2, 3, {0.1, 0.9, 0.2, 0.8}, 0.05, 0.1);
  const Box first = grid.panel(0, 0);
  const Box last = grid.panel(1, 2);
  EXPECT_DOUBLE_EQ(first.left, 0.1);
  EXPECT_DOUBLE_EQ(first.top, 0.8);
  EXPECT_NEAR(last.right, 0.9, 1e-12);
  EXPECT_NEAR(last.bottom, 0.2, 1e-12);
  EXPECT_NEAR(first.right - first.left, (0.8 - 2 * 0.05) / 3, 1e-12);
  EXPECT_NEAR(first.top - first.bottom, (0.6 - 0.1) / 2, 1e-12);
}

}  // namespace
}  // namespace abcirl::report

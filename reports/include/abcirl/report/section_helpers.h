#pragma once

// Helpers shared by the report's section files (report_*.cpp, section_*.cpp); internal to
// reports/.
#include <algorithm>
#include <string>
#include <vector>

#include <abcirl/core/format.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/report.h>

namespace abcirl::report::section_helpers {

using Column = MarkdownTable::Column;

inline std::string summary_cell(const std::vector<double>& values, int decimals) {
  return format_summary(summarize(values), decimals);
}

// For quantities that span decades (beta): three significant digits.
inline std::string format_significant_summary(const Summary& summary) {
  auto text = [](double value) { return format_significant(value, 3); };
  return text(summary.median) + " [" + text(summary.lower_quartile) + ", " +
         text(summary.upper_quartile) + "]";
}

// "1-10" for consecutive seeds, "1, 3, 5" otherwise.
inline std::string seed_ranges(std::vector<long long> seeds) {
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  std::vector<std::string> parts;
  for (std::size_t k = 0; k < seeds.size();) {
    std::size_t end = k;
    while (end + 1 < seeds.size() && seeds[end + 1] == seeds[end] + 1) ++end;
    parts.push_back(end > k + 1 ? std::to_string(seeds[k]) + "-" + std::to_string(seeds[end])
                                : std::to_string(seeds[k]));
    if (end == k + 1) parts.push_back(std::to_string(seeds[end]));
    k = end + 1;
  }
  return parts.empty() ? "n/a" : join(parts);
}

inline std::string figure_block(const std::vector<Figure>& figures, const std::string& name) {
  const Figure* figure = find_figure(figures, name);
  if (!figure) return "";
  return "![" + figure->title + "](" + std::string(kFiguresFolder) + "/" + figure->name +
         ".svg)\n\n*" + figure->caption + "*\n\n";
}

inline std::string ai_text(int ai) { return "AI " + std::to_string(ai); }

// Sections 2-5 give each experiment its own table under its title; `fill(experiment, table)`
// adds the rows.
template <typename Fill>
inline std::string experiment_tables(const ResultSet& results, const std::vector<Column>& columns,
                                     Fill fill) {
  std::string text;
  for (const ExperimentResults& experiment : results.experiments) {
    text += "### " + experiment_title(experiment) + "\n\n";
    MarkdownTable table(columns);
    fill(experiment, table);
    text += table.render() + "\n";
  }
  return text;
}

// Calls visit(ai, method, subset) for every AI of `experiment` x method x subset, the row order
// of the tables of sections 2 and 4-6.
template <typename Visit>
void for_each_group(const ExperimentResults& experiment, const std::vector<std::string>& methods,
                    const std::vector<std::string>& subsets, Visit visit) {
  for (const int ai : experiment.ais) {
    for (const std::string& method : methods) {
      for (const std::string& subset : subsets) visit(ai, method, subset);
    }
  }
}

}  // namespace abcirl::report::section_helpers

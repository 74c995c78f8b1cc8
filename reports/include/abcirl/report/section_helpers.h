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

// The anchor GitHub gives a heading: lower case, spaces to '-', every character other than a
// letter, a digit, '-' or '_' dropped.
inline std::string heading_anchor(const std::string& heading) {
  std::string anchor;
  for (const char c : heading) {
    if (c >= 'A' && c <= 'Z') {
      anchor += static_cast<char>(c - 'A' + 'a');
    } else if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_') {
      anchor += c;
    } else if (c == ' ') {
      anchor += '-';
    }
  }
  return anchor;
}

// `section` with `lead` (its figures) moved up to just below its "## " heading: every topic
// section of REPORT.md is led by its figure.
inline std::string led_by(const std::string& section, const std::string& lead) {
  const std::size_t end = section.find("\n\n");
  if (end == std::string::npos || lead.empty()) return section + lead;
  return section.substr(0, end + 2) + lead + section.substr(end + 2);
}

// REPORT.md keeps a section's figure and findings; its long tables go to APPENDIX.md under
// "## heading". Returns the line that links REPORT.md to them ("" when `body` is empty).
inline std::string to_appendix(std::string& appendix, const std::string& heading,
                               const std::string& body, const std::string& what) {
  if (body.empty()) return "";
  appendix += "## " + heading + "\n\n" + body;
  return what + ": [APPENDIX.md](APPENDIX.md#" + heading_anchor(heading) + ").\n\n";
}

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

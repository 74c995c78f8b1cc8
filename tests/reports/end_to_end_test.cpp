// The whole pipeline on a reduced configuration: `abcirl run` on two small experiments, then
// `abcirl-report` on its tables, twice, and on broken copies of them.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "figure_checks.h"
#include "support/child_process.h"
#include "support/test_support.h"
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/folder_lock.h>
#include <abcirl/core/ownership.h>
#include <abcirl/core/version.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/gnuplot.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/report.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/switching_section.h>
#include <abcirl/results/experiment_table.h>
#include <abcirl/results/load_results.h>

namespace abcirl::report {
namespace {

namespace fs = std::filesystem;

// Two AIs, two obstacle sets, N = 200: each run takes a fraction of a second.
constexpr const char* kExperimentA = R"({
  "name": "e2e-primary",
  "description": "end-to-end test: primary controller alone",
  "ais": [ { "sigma": 0.55, "alpha": 0.72 }, { "sigma": 0.62, "alpha": 0.98 } ],
  "obstacle_sets": [1, 2],
  "max_transitions": 200,
  "snapshot_steps": [60, 61, 62, 63, 64],
  "closed_loop": { "seeds": 2 },
  "identifiability": true
})";

// e2e-primary's runs cut at N = 100 (the run-length section).
constexpr const char* kPrefix = R"({
  "name": "e2e-primary-short",
  "description": "end-to-end test: e2e-primary cut at N = 100",
  "prefix_of": "e2e-primary",
  "ais": [ { "sigma": 0.55, "alpha": 0.72 }, { "sigma": 0.62, "alpha": 0.98 } ],
  "obstacle_sets": [1, 2],
  "max_transitions": 100
})";

// Truths from a prior, three demonstrators (the calibration section and Fig. 12).
constexpr const char* kCalibration = R"({
  "name": "e2e-calibration",
  "kind": "calibration",
  "description": "end-to-end test: calibration",
  "theta_sample": { "prior": { "sigma": [0.3, 1.2], "alpha": [0.2, 0.9] }, "count": 4, "seed": 3 },
  "demonstrators": [ { "kind": "apf" }, { "kind": "lmdp", "beta": 800 }, { "kind": "rl", "count": 2 } ],
  "obstacle_sets": [1, 2],
  "max_transitions": 60,
  "methods": [ "grid/exponential", "grid/gaussian" ]
})";

constexpr const char* kExperimentB = R"({
  "name": "e2e-secondary",
  "description": "end-to-end test: an alpha = 1 secondary controller",
  "ais": [ { "sigma": 0.55, "alpha": 0.72 }, { "sigma": 0.62, "alpha": 0.98 } ],
  "obstacle_sets": [1, 2],
  "max_transitions": 200,
  "secondary": { "alpha": 1.0, "trigger_distance": 1.0, "engaged_steps": 10 },
  "snapshot_steps": [60, 61, 62, 63, 64],
  "closed_loop": { "seeds": 0 }
})";

// A bandwidth study of e2e-primary: three kernels at two widths each.
constexpr const char* kSweep = R"({
  "name": "e2e-sweep",
  "description": "end-to-end test: kernel bandwidth study",
  "sweep_of": "e2e-primary",
  "ais": [ { "sigma": 0.55, "alpha": 0.72 } ],
  "obstacle_sets": [1, 2],
  "max_transitions": 100,
  "methods": [ "grid/exponential:gamma=3", "grid/exponential:gamma=10", "grid/gaussian",
               "grid/gaussian:bandwidth=2", "grid/gaussian-variance",
               "grid/gaussian-variance:bandwidth=0.5" ],
  "pooled_mle": false
})";

struct CommandResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

CommandResult run_command(const std::string& command, const fs::path& log) {
  const int status = std::system((command + " > " + shell_quote(log.string()) + " 2>&1").c_str());
  CommandResult result;
  result.status = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  result.output = read_file(log);
  return result;
}

std::string report_command(const fs::path& results, const fs::path& out) {
  return shell_quote(ABCIRL_REPORT_EXECUTABLE) + " --results " + shell_quote(results.string()) +
         " --out " + shell_quote(out.string()) + " -q";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Unescaped '|' characters of a Markdown table line.
int pipes(const std::string& line) {
  int count = 0;
  for (std::size_t k = 0; k < line.size(); ++k) {
    if (line[k] == '|' && (k == 0 || line[k - 1] != '\\')) ++count;
  }
  return count;
}

// Sections of REPORT.md by their "## " heading.
std::map<std::string, std::string> sections_of(const std::string& report) {
  std::map<std::string, std::string> sections;
  std::string name = "(header)";
  for (const std::string& line : lines_of(report)) {
    if (line.rfind("## ", 0) == 0) {
      name = line.substr(3);
      continue;
    }
    sections[name] += line + "\n";
  }
  return sections;
}

std::string section_starting(const std::map<std::string, std::string>& sections,
                             const std::string& prefix) {
  for (const auto& [name, text] : sections) {
    if (name.rfind(prefix, 0) == 0) return text;
  }
  return {};
}

class ReportEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new abcirl::testing::TemporaryFolder();
    const fs::path root = folder_->path();
    write_file_atomically(root / "configs" / "a.json", kExperimentA);
    write_file_atomically(root / "configs" / "b.json", kExperimentB);
    write_file_atomically(root / "configs" / "sweep.json", kSweep);
    write_file_atomically(root / "configs" / "prefix.json", kPrefix);
    write_file_atomically(root / "configs" / "calibration.json", kCalibration);
    const CommandResult simulate = run_command(
        shell_quote(ABCIRL_EXECUTABLE) + " run " + shell_quote((root / "configs/a.json").string()) +
            " " + shell_quote((root / "configs/b.json").string()) + " " +
            shell_quote((root / "configs/sweep.json").string()) + " " +
            shell_quote((root / "configs/prefix.json").string()) + " " +
            shell_quote((root / "configs/calibration.json").string()) + " --out " +
            shell_quote(results().string()) + " -j 2 -q",
        root / "run.log");
    run_status_ = simulate.status;
    run_output_ = new std::string(simulate.output);
    if (run_status_ != 0) return;
    const CommandResult first = run_command(report_command(results(), out()), root / "report.log");
    report_status_ = first.status;
    report_output_ = new std::string(first.output);
  }

  static void TearDownTestSuite() {
    delete folder_;
    delete run_output_;
    delete report_output_;
    folder_ = nullptr;
  }

  void SetUp() override {
    ASSERT_EQ(run_status_, 0) << "abcirl run failed:\n" << *run_output_;
    ASSERT_EQ(report_status_, 0) << "abcirl-report failed:\n" << *report_output_;
  }

  static fs::path results() { return folder_->path() / "results"; }
  // Inside the results folder on purpose: the report must ignore its own output folder.
  static fs::path out() { return results() / "report"; }
  static fs::path scratch(const std::string& name) { return folder_->path() / name; }

  static std::vector<std::string> sidecar_methods(const std::string& experiment) {
    const auto sidecar =
        nlohmann::json::parse(read_file(results() / experiment / "experiment.json"));
    return sidecar.at("methods").get<std::vector<std::string>>();
  }

  static bool has_mle_rows(const std::string& experiment) {
    return experiment_table_text(results() / experiment, "estimates").find(",mle,") !=
           std::string::npos;
  }

  static abcirl::testing::TemporaryFolder* folder_;
  static int run_status_;
  static int report_status_;
  static std::string* run_output_;
  static std::string* report_output_;
};

abcirl::testing::TemporaryFolder* ReportEndToEnd::folder_ = nullptr;
int ReportEndToEnd::run_status_ = -1;
int ReportEndToEnd::report_status_ = -1;
std::string* ReportEndToEnd::run_output_ = nullptr;
std::string* ReportEndToEnd::report_output_ = nullptr;

// Every figure, rendered through the report's own figure writer: well-formed SVG, every plotted
// value inside its panel's axes, and no two legend entries of one colour.
TEST_F(ReportEndToEnd, EveryFigureParsesCoversItsDataAndGivesEachSeriesItsOwnColour) {
  const ResultSet loaded = load_results(results());
  std::vector<Figure> figures = build_figures(loaded);
  if (std::optional<Figure> switching = switching_figure(loaded)) figures.push_back(*switching);
  std::set<std::string> names;
  for (const Figure& figure : figures) names.insert(figure.name);
  for (const char* expected :
       {"fig00-summary", "fig02-posteriors", "fig03-r2", "fig05-r2-vs-primary-share",
        "fig06-epsilon-log", "fig08-entropy-histograms", "fig09-entropy-series", "fig10-bandwidth",
        "fig11-switching", "fig12-calibration-ranks", "fig13-closed-loop", "fig14-identifiability",
        "fig15-run-length"}) {
    EXPECT_TRUE(names.count(expected)) << expected;
  }
  const testing::TemporaryFolder work;
  const GnuplotRenderer renderer("gnuplot", work.path());
  for (const Figure& figure : figures) {
    SCOPED_TRACE(figure.name);
    EXPECT_EQ(figure_checks::xml_problem(renderer.render(figure)), "");
    for (const std::string& problem : figure_checks::values_outside_axes(figure))
      ADD_FAILURE() << problem;
    for (const std::string& problem : figure_checks::shared_legend_colours(figure)) {
      ADD_FAILURE() << problem;
    }
  }
}

// The checks themselves can fail: a value beyond the axis, two titles of one colour, an
// element left open.
TEST(FigureChecks, FindAValueOffTheAxesASharedColourAndBrokenXml) {
  Figure figure;
  figure.name = "check";
  figure.data = {{"a.dat", "0.5 0.5\n2 0.5\n"}};
  figure.script =
      "set xrange [0:1]\nset yrange [0:1]\nplot 'a.dat' using 1:2 title 'one' with lines lc rgb "
      "'#000000', NaN title 'two' with lines lc rgb '#000000'\n";
  EXPECT_EQ(figure_checks::values_outside_axes(figure).size(), 1u);
  EXPECT_EQ(figure_checks::shared_legend_colours(figure).size(), 1u);
  figure.script = "set autoscale\nplot 'a.dat' using 1:2 notitle\n";
  EXPECT_TRUE(figure_checks::values_outside_axes(figure).empty());
  EXPECT_EQ(figure_checks::xml_problem("<svg><g></svg>"), "</svg> closes nothing open");
  EXPECT_EQ(figure_checks::xml_problem("<?xml version='1.0'?><svg a='>'><g/></svg>"), "");
}

// One colour per method in every figure: the palette has no repeated colour, and every method
// of the study's configs and of the calibration gets a colour of its own.
TEST(FigurePalette, EveryMethodHasItsOwnColour) {
  const std::vector<std::string>& palette = method_palette();
  EXPECT_EQ(std::set<std::string>(palette.begin(), palette.end()).size(), palette.size());
  const std::vector<std::string> methods = {
      "grid/exponential:gamma=10",
      "grid/gaussian",
      "grid/gaussian-variance",
      "windowed:w=5/exponential:gamma=10",
      "windowed:w=5/gaussian",
      "windowed:w=5/gaussian-variance",
      "fitted-exponential:first=50:growth=4",
      "likelihood",
      "mle",
      "mle-robust",
      "smc:ess=0.5:moves=2:particles=160:seed=1:shown=8:steps=48/exponential:gamma=10",
      "reference",
      "true-theta",
      "uniform-prior",
      "demonstrator",
      "mle/lmdp"};
  // A sampler and a bandwidth variant take their family's colour from their typed description.
  const auto described = [](const std::string& label, const std::string& scheme,
                            const std::string& kernel_label) {
    MethodDescription method;
    method.label = label;
    method.scheme = scheme;
    method.scheme_label = label.substr(0, label.find('/'));
    method.kernel = "exponential";
    method.kernel_label = kernel_label;
    return method;
  };
  const MethodDescription smc = described(methods[10], "smc", "exponential:gamma=10");
  std::set<std::string> colours;
  for (const std::string& method : methods) {
    colours.insert(method_color(method, method == smc.label ? &smc : nullptr));
  }
  EXPECT_EQ(colours.size(), methods.size());
  const MethodDescription variant =
      described("grid/exponential:gamma=30", "grid", "exponential:gamma=30");
  EXPECT_EQ(method_color(variant.label, &variant), method_color("grid/exponential:gamma=10"));
  EXPECT_EQ(method_color(smc.label, &smc), method_color("smc"));
  // Without a description, a label's text is never read for a family: a spare colour.
  EXPECT_NE(method_color(variant.label), method_color("grid/exponential:gamma=10"));
}

TEST_F(ReportEndToEnd, WritesReportCostsAndEveryLinkedFigure) {
  ASSERT_TRUE(fs::exists(out() / "REPORT.md"));
  ASSERT_TRUE(fs::exists(out() / "COSTS.md"));
  const std::string report = read_file(out() / "REPORT.md");
  const std::regex link(R"(\]\(figures/([A-Za-z0-9_.-]+\.svg)\))");
  std::set<std::string> linked;
  for (auto it = std::sregex_iterator(report.begin(), report.end(), link);
       it != std::sregex_iterator(); ++it) {
    linked.insert((*it)[1]);
  }
  EXPECT_GE(linked.size(), 9u) << "figures 1-9 and variants";
  std::set<std::string> present;
  for (const fs::directory_entry& entry : fs::directory_iterator(out() / "figures")) {
    present.insert(entry.path().filename().string());
  }
  EXPECT_EQ(linked, present) << "every figure linked, every link a file";
  EXPECT_LT(present.size(), 30u);
  for (const std::string& name : present) {
    const std::string svg = read_file(out() / "figures" / name);
    EXPECT_TRUE(svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0) << name;
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_TRUE(looks_like_svg(svg)) << name << " does not close </svg>";
    EXPECT_LT(svg.size(), 1024u * 1024u) << name;
  }
  // No gnuplot scripts or data beside the report; the manifest lists what was written.
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(out())) {
    const std::string extension = entry.path().extension().string();
    EXPECT_TRUE(entry.is_directory() || extension == ".md" || extension == ".svg" ||
                entry.path().filename() == kManifestFile)
        << entry.path();
  }
  const std::optional<OwnershipRecord> manifest = OwnershipRecord::read(out() / kManifestFile);
  ASSERT_TRUE(manifest.has_value());
  EXPECT_TRUE(manifest->owns("REPORT.md", read_file(out() / "REPORT.md")));
  for (const std::string& name : present) {
    EXPECT_TRUE(manifest->owns("figures/" + name, read_file(out() / "figures" / name))) << name;
  }
}

TEST_F(ReportEndToEnd, HeaderRecordsFingerprintsAndRegeneration) {
  const std::string report = read_file(out() / "REPORT.md");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(report, match,
                                std::regex(R"((^|\n)source fingerprint: ([0-9a-f]{16})\n)")));
  EXPECT_EQ(match[2].str(), std::string(source_fingerprint()));
  EXPECT_TRUE(std::regex_search(report, std::regex(R"(\ninput fingerprint: [0-9a-f]{16}\n)")));
  EXPECT_NE(report.find("bash scripts/reproduce.sh"), std::string::npos);
  EXPECT_NE(report.find("`COSTS.md`"), std::string::npos);
  EXPECT_NE(report.find(std::string(version())), std::string::npos);
  EXPECT_EQ(report.find("seconds per run"), std::string::npos)
      << "wall-clock time belongs in COSTS.md";
  EXPECT_NE(read_file(out() / "COSTS.md").find("seconds per run"), std::string::npos);
}

TEST_F(ReportEndToEnd, EveryTableIsWellFormedAndListsEveryMethod) {
  const std::string report = read_file(out() / "REPORT.md");
  const ResultSet loaded = load_results(results());
  // Each table's rows have as many cells as its header.
  int header_pipes = -1;
  int tables = 0;
  for (const std::string& line : lines_of(report)) {
    if (line.rfind("|", 0) != 0) {
      header_pipes = -1;
      continue;
    }
    if (header_pipes < 0) {
      header_pipes = pipes(line);
      ++tables;
    }
    EXPECT_EQ(pipes(line), header_pipes) << line;
  }
  EXPECT_GE(tables, 8);
  const auto sections = sections_of(report);
  for (const std::string heading : {"Claims", "1. ", "2. ", "3. ", "4. ", "5. ", "6. ", "7. "}) {
    EXPECT_FALSE(section_starting(sections, heading).empty()) << "section " << heading;
  }
  // The per-AI tables of sections 2-6 are in the appendix.
  const std::string appendix = read_file(out() / "APPENDIX.md");
  const auto appendix_sections = sections_of(appendix);
  EXPECT_EQ(report.find("## Summary"), report.find("## ")) << "the report leads with its findings";
  for (const std::string experiment : {"e2e-primary", "e2e-secondary"}) {
    EXPECT_NE(appendix.find("### " + experiment), std::string::npos);
    for (const std::string& method : sidecar_methods(experiment)) {
      for (const std::string heading :
           {"R-squared per AI", "R-squared against", "Posterior predictive", "Posterior entropy"}) {
        EXPECT_NE(section_starting(appendix_sections, heading).find("| AI 1 | " + method + " |"),
                  std::string::npos)
            << "appendix section " << heading << " has no row for " << method;
      }
      // Section 6 summarises every method over AIs, methods with identical cells in one row;
      // its per-AI rows are in the appendix.
      const std::string alias = code_span(method_alias(loaded, method));
      const std::regex summary_row("\\| " + experiment + " \\| [^|]*" + alias + "[,| ]");
      EXPECT_TRUE(std::regex_search(section_starting(sections, "6. "), summary_row))
          << "section 6 has no summary row for " << method;
      EXPECT_NE(section_starting(appendix_sections, "Parameter recovery per AI")
                    .find("| AI 1 | " + alias + " |"),
                std::string::npos)
          << "the appendix has no recovery row for " << method;
      // Every method is scored out of sample, under its alias, per experiment in the appendix.
      EXPECT_NE(section_starting(appendix_sections, "Out-of-sample comparison per experiment")
                    .find("| " + alias + " |"),
                std::string::npos)
          << "no out-of-sample row for " << method;
    }
    if (has_mle_rows(experiment)) {
      EXPECT_NE(section_starting(appendix_sections, "Parameter recovery per AI")
                    .find("| AI 1 | `MLE` | primary |"),
                std::string::npos);
    }
  }
  // Every claim of the summary table has one of the four verdicts.
  const std::regex verdict(
      R"(^\| [0-9]+ \| .* \| \*\*(reproduced|partly reproduced|not reproduced|not assessable)\*\*)");
  int claims = 0;
  for (const std::string& line : lines_of(section_starting(sections, "Summary"))) {
    if (std::regex_search(line, verdict)) ++claims;
  }
  EXPECT_EQ(claims, 9);
}

// REPORT.md is a report a reader can take in: under 400 lines, its aliases defined before any
// table names them, and every link into APPENDIX.md lands on one of the appendix's headings.
TEST_F(ReportEndToEnd, ReportIsShortDefinesItsAliasesFirstAndLinksTheAppendix) {
  const std::string report = read_file(out() / "REPORT.md");
  const std::string appendix = read_file(out() / "APPENDIX.md");
  EXPECT_LT(lines_of(report).size(), 400u);
  // The report opens with its summary, and the summary with its figure, before the claims.
  const std::size_t summary = report.find("## Summary");
  const std::size_t figure = report.find("](figures/fig00-summary.svg)");
  EXPECT_NE(summary, std::string::npos);
  EXPECT_EQ(report.find("\n## "), summary - 1);  // the first section
  EXPECT_GT(figure, summary);
  EXPECT_LT(figure, report.find("## Claims of the study"));
  const ResultSet loaded = load_results(results());
  std::set<std::string> aliases;
  for (const std::string experiment : {"e2e-primary", "e2e-secondary", "e2e-sweep"}) {
    for (const std::string& method : sidecar_methods(experiment)) {
      const std::string alias = method_alias(loaded, method);
      if (alias != method) aliases.insert(alias);
    }
  }
  for (const char* baseline :
       {kUniformBaseline, kPriorPredictiveBaseline, kOracleBaseline, kTrueControllerBaseline}) {
    aliases.insert(method_alias(loaded, baseline));
  }
  aliases.insert("MLE");
  const std::regex span("`([^`]+)`");
  for (const auto& [name, text] : {std::pair{"REPORT.md", &report}, {"APPENDIX.md", &appendix}}) {
    std::size_t position = 0;
    int checked = 0;
    for (const std::string& line : lines_of(*text)) {
      if (line.rfind("|", 0) == 0) {
        for (auto it = std::sregex_iterator(line.begin(), line.end(), span);
             it != std::sregex_iterator(); ++it) {
          const std::string alias = (*it)[1];
          if (!aliases.count(alias)) continue;
          ++checked;
          const std::size_t defined = text->find("`" + alias + "` = ");
          EXPECT_LT(defined, position) << name << ": `" << alias << "` is used before it is "
                                       << "defined: " << line;
        }
      }
      position += line.size() + 1;
    }
    EXPECT_GT(checked, 10) << name;
  }
  std::set<std::string> anchors;
  for (const std::string& line : lines_of(appendix)) {
    if (line.rfind("## ", 0) == 0) anchors.insert(section_helpers::heading_anchor(line.substr(3)));
  }
  const std::regex link(R"(\]\(APPENDIX\.md#([^)]+)\))");
  int links = 0;
  for (auto it = std::sregex_iterator(report.begin(), report.end(), link);
       it != std::sregex_iterator(); ++it) {
    ++links;
    EXPECT_TRUE(anchors.count((*it)[1])) << "no appendix heading for #" << (*it)[1];
  }
  EXPECT_GE(links, 10);
}

// Section 6 shows the coverage of every interval kind of the pooled fit against the truth and
// the pseudo-true value, per experiment; no standard error is printed as 0.000.
TEST_F(ReportEndToEnd, RecoveryShowsCoveragePerIntervalKindAgainstBothTargets) {
  const std::string report = read_file(out() / "REPORT.md");
  const std::string recovery = section_starting(sections_of(report), "6. ");
  for (const std::string column : {"| e2e-primary truth |", "| e2e-primary pseudo-true |"}) {
    EXPECT_NE(recovery.find(column), std::string::npos) << column;
  }
  for (const std::string kind :
       {"| observed information |", "| independence sandwich |", "| Newey-West HAC |",
        "| moving-block bootstrap |", "| profile likelihood |"}) {
    EXPECT_NE(recovery.find("| sigma " + kind), std::string::npos) << kind;
  }
  EXPECT_NE(recovery.find("| LMDP calibration truth |"), std::string::npos);
  // The LMDP column says how many runs its rows leave out (no Wald interval on a bound).
  EXPECT_NE(recovery.find(" have no Wald interval (the optimum on a bound"), std::string::npos);
  const std::string appendix = read_file(out() / "APPENDIX.md");
  const std::string per_ai = section_starting(sections_of(appendix), "Parameter recovery per AI");
  const std::size_t coverage = per_ai.find("### Coverage of the pooled fits' intervals per AI");
  ASSERT_NE(coverage, std::string::npos);
  // The standard-error columns (8-11: observed information, sandwich, HAC, bootstrap) carry
  // three significant figures.
  int rows = 0;
  for (const std::string& line : lines_of(per_ai.substr(coverage))) {
    if (line.rfind("| AI ", 0) != 0) continue;
    ++rows;
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, '|');) cells.push_back(cell);
    ASSERT_GT(cells.size(), 11u) << line;
    for (std::size_t k = 8; k <= 11; ++k) {
      EXPECT_EQ(cells[k].find("0.000"), std::string::npos) << line;
    }
  }
  EXPECT_GT(rows, 0);
}

// The bandwidth study appears only in its own section, with a row per kernel width and its
// figure; the study's sections do not list it as an experiment.
TEST_F(ReportEndToEnd, BandwidthStudyHasItsOwnSectionOnly) {
  const std::string report = read_file(out() / "REPORT.md");
  const auto sections = sections_of(report);
  const std::string bandwidth = section_starting(sections, "9. Kernel bandwidth");
  ASSERT_FALSE(bandwidth.empty());
  // The section is led by its figure; its tables are in the appendix.
  EXPECT_EQ(bandwidth.find("![Fig. 10"), 1u);
  EXPECT_NE(bandwidth.find("Along each run the highest median log score is"), std::string::npos);
  const std::string tables = section_starting(sections_of(read_file(out() / "APPENDIX.md")),
                                              "Kernel bandwidth per experiment");
  EXPECT_NE(tables.find("### e2e-primary (e2e-sweep, 2 runs)"), std::string::npos);
  for (const std::string alias : {"G-E3", "G-E10", "G-G", "G-Gx2", "G-GV", "G-GVx0.5"}) {
    EXPECT_NE(tables.find("| `" + alias + "` |"), std::string::npos) << alias;
  }
  EXPECT_NE(bandwidth.find("figures/fig10-bandwidth.svg"), std::string::npos);
  EXPECT_TRUE(fs::exists(out() / "figures" / "fig10-bandwidth.svg"));
  EXPECT_EQ(section_starting(sections, "1. ").find("e2e-sweep"), std::string::npos);
  EXPECT_EQ(section_starting(sections, "Summary").find("e2e-sweep"), std::string::npos);
}

TEST_F(ReportEndToEnd, RegenerationIsByteIdentical) {
  const fs::path second = scratch("second");
  const CommandResult again = run_command(report_command(results(), second), scratch("again.log"));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(read_file(out() / "REPORT.md"), read_file(second / "REPORT.md"));
  EXPECT_EQ(read_file(out() / "APPENDIX.md"), read_file(second / "APPENDIX.md"));
  for (const fs::directory_entry& entry : fs::directory_iterator(out() / "figures")) {
    EXPECT_EQ(read_file(entry.path()), read_file(second / "figures" / entry.path().filename()))
        << entry.path().filename();
  }
}

TEST_F(ReportEndToEnd, MissingResultsFolderExitsWithInputError) {
  const fs::path missing = scratch("no-such-folder");
  const CommandResult result =
      run_command(report_command(missing, scratch("none")), scratch("missing.log"));
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find(missing.string()), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(scratch("none") / "REPORT.md"));
}

TEST_F(ReportEndToEnd, BrokenTableNamesTheFileAndKeepsThePreviousReport) {
  const fs::path broken = scratch("broken");
  fs::copy(results(), broken, fs::copy_options::recursive);
  fs::remove_all(broken / "report");
  const fs::path kept = scratch("kept");
  fs::create_directories(kept);
  fs::copy(out() / "REPORT.md", kept / "REPORT.md");
  const std::string before = read_file(kept / "REPORT.md");

  // A truncated row: drop the last field of line 3 of a run's table.
  const fs::path table = broken / "e2e-secondary" / "runs" / "ai1-set02" / "r2.csv.zst";
  std::vector<std::string> lines = lines_of(read_text(table));
  ASSERT_GT(lines.size(), 3u);
  lines[2] = lines[2].substr(0, lines[2].rfind(','));
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  write_text_atomically(table, text);
  CommandResult result = run_command(report_command(broken, kept), scratch("broken.log"));
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find("ai1-set02/r2.csv.zst:3"), std::string::npos) << result.output;
  EXPECT_EQ(read_file(kept / "REPORT.md"), before);

  // A bad number.
  const fs::path runs = broken / "e2e-primary" / "runs" / "ai2-set01" / "runs.csv.zst";
  lines = lines_of(read_text(runs));
  ASSERT_GT(lines.size(), 1u);
  lines[1] = std::regex_replace(lines[1], std::regex(",[^,]*$"), ",0.9x");
  text.clear();
  for (const std::string& line : lines) text += line + "\n";
  write_text_atomically(runs, text);
  result = run_command(report_command(broken, kept), scratch("number.log"));
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find("ai2-set01/runs.csv.zst:2"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("primary_share"), std::string::npos) << result.output;

  // A missing table (runs.csv repaired first).
  fs::copy_file(results() / "e2e-primary" / "runs" / "ai2-set01" / "runs.csv.zst", runs,
                fs::copy_options::overwrite_existing);
  const fs::path entropy = broken / "e2e-primary" / "runs" / "ai1-set01" / "entropy.csv.zst";
  fs::remove(entropy);
  result = run_command(report_command(broken, kept), scratch("missing-table.log"));
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find("ai1-set01/entropy.csv"), std::string::npos) << result.output;
  EXPECT_EQ(read_file(kept / "REPORT.md"), before);
  EXPECT_FALSE(fs::exists(kept / "figures"));
}

// The generator removed every SVG under figures/ that it did not draw, a user's own diagram
// too, and overwrote any REPORT.md. It now replaces or removes only what its manifest says it
// wrote, with the bytes it wrote.
TEST_F(ReportEndToEnd, OnlyFilesItWroteAreReplacedOrRemoved) {
  const fs::path own = scratch("own");
  fs::copy(out(), own, fs::copy_options::recursive);
  write_file_atomically(own / "figures" / "my-diagram.svg", "<svg>mine</svg>\n");
  write_file_atomically(own / "figures" / "fig99-dropped.svg", "<svg>old figure</svg>\n");
  std::optional<OwnershipRecord> manifest = OwnershipRecord::read(own / kManifestFile);
  ASSERT_TRUE(manifest.has_value());
  manifest->add("figures/fig99-dropped.svg", "<svg>old figure</svg>\n");
  manifest->write(own / kManifestFile);
  CommandResult result = run_command(report_command(results(), own), scratch("own.log"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(read_file(own / "figures" / "my-diagram.svg"), "<svg>mine</svg>\n");
  EXPECT_FALSE(fs::exists(own / "figures" / "fig99-dropped.svg"));
  EXPECT_EQ(read_file(own / "REPORT.md"), read_file(out() / "REPORT.md"));

  // A REPORT.md that someone else wrote is refused, and nothing is written beside it.
  const fs::path notes = scratch("notes");
  write_file_atomically(notes / "REPORT.md", "# My notes\n");
  result = run_command(report_command(results(), notes), scratch("notes.log"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find((notes / "REPORT.md").string() + ": exists and abcirl-report did "
                                                                "not write it"),
            std::string::npos)
      << result.output;
  EXPECT_EQ(read_file(notes / "REPORT.md"), "# My notes\n");
  EXPECT_FALSE(fs::exists(notes / "figures"));

  // A --gnuplot that cannot run is a bad flag value (exit 2), found before anything is written.
  result = run_command(report_command(results(), scratch("no-gnuplot")) + " --gnuplot /nonexistent",
                       scratch("no-gnuplot.log"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("--gnuplot = '/nonexistent'"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(scratch("no-gnuplot")));
}

// Item: adding notes.md to the manifest got it deleted; a folder without a manifest lost the
// user's figures/fig02-posteriors.svg; an edited REPORT.md was overwritten.
TEST_F(ReportEndToEnd, TheManifestCannotBeFakedAndItsAbsenceLosesNothing) {
  const fs::path edited = scratch("edited-manifest");
  fs::copy(out(), edited, fs::copy_options::recursive);
  write_file_atomically(edited / "notes.md", "my notes\n");
  write_file_atomically(edited / kManifestFile,
                        read_file(edited / kManifestFile) + "0123456789abcdef notes.md\n");
  CommandResult result = run_command(report_command(results(), edited), scratch("edited.log"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find(kManifestFile), std::string::npos) << result.output;
  EXPECT_EQ(read_file(edited / "notes.md"), "my notes\n");

  // A manifest abcirl-report wrote names only its own paths: notes.md listed there is ignored.
  std::optional<OwnershipRecord> manifest = OwnershipRecord::read(out() / kManifestFile);
  ASSERT_TRUE(manifest.has_value());
  manifest->add("notes.md", "my notes\n");
  manifest->write(edited / kManifestFile);
  result = run_command(report_command(results(), edited), scratch("listed.log"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(read_file(edited / "notes.md"), "my notes\n");

  const fs::path bare = scratch("no-manifest");
  fs::create_directories(bare / "figures");
  write_file_atomically(bare / "figures" / "fig02-posteriors.svg", "<svg>my drawing</svg>\n");
  result = run_command(report_command(results(), bare), scratch("bare.log"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("fig02-posteriors.svg: exists and abcirl-report did not write it"),
            std::string::npos)
      << result.output;
  EXPECT_EQ(read_file(bare / "figures" / "fig02-posteriors.svg"), "<svg>my drawing</svg>\n");
  EXPECT_FALSE(fs::exists(bare / "REPORT.md"));

  // A manifest of the older form (paths only, as committed reports have): the files it lists
  // that are written now are replaced; without checksums it gets nothing removed.
  const fs::path legacy = scratch("legacy");
  fs::copy(out(), legacy, fs::copy_options::recursive);
  std::string paths =
      "# Files abcirl-report wrote here; it removes only these when they become stale.\n";
  for (const std::string& path : manifest->paths()) {
    if (path != "notes.md") paths += path + "\n";
  }
  write_file_atomically(legacy / kManifestFile, paths + "figures/fig98-old.svg\n");
  write_file_atomically(legacy / "figures" / "fig98-old.svg", "<svg>old</svg>\n");
  write_file_atomically(legacy / "REPORT.md", "# an older report\n");
  result = run_command(report_command(results(), legacy) + " 2>&1", scratch("legacy.log"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(read_file(legacy / "REPORT.md"), read_file(out() / "REPORT.md"));
  EXPECT_EQ(read_file(legacy / "figures" / "fig98-old.svg"), "<svg>old</svg>\n");
  EXPECT_NE(result.output.find("fig98-old.svg: an older manifest lists it"), std::string::npos)
      << result.output;

  const fs::path changed = scratch("changed-report");
  fs::copy(out(), changed, fs::copy_options::recursive);
  write_file_atomically(changed / "REPORT.md", read_file(changed / "REPORT.md") + "my edit\n");
  result = run_command(report_command(results(), changed), scratch("changed.log"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("REPORT.md: changed since abcirl wrote it"), std::string::npos)
      << result.output;
}

// A failure while writing (here a file-size limit standing in for a full disk, hit by the
// last figure) leaves the previous report and figures exactly as they were: everything is
// staged before anything is replaced.
TEST_F(ReportEndToEnd, AFailureWhileWritingLeavesThePreviousReportExactlyAsItWas) {
  const fs::path subset = scratch("subset");
  fs::create_directories(subset);
  fs::copy(results() / "e2e-primary", subset / "e2e-primary", fs::copy_options::recursive);
  const fs::path previous = scratch("previous");
  CommandResult result = run_command(report_command(subset, previous), scratch("previous.log"));
  ASSERT_EQ(result.status, 0) << result.output;
  const auto before = testing::files_under(previous);

  // gnuplot itself runs without the limit, and pads the last figure past it.
  const fs::path wrapper = scratch("padding-gnuplot");
  write_file_atomically(wrapper, R"(#!/bin/bash
ulimit -S -f unlimited
gnuplot "$@" || exit $?
case "$1" in fig09*)
  for svg in fig09*.svg; do
    { head -n 1 "$svg"; head -c 4000000 /dev/zero | tr '\0' ' '; echo; tail -n +2 "$svg"; } > padded
    mv padded "$svg"
  done;;
esac
)");
  fs::permissions(wrapper, fs::perms::owner_all);
  const std::string limited = "ulimit -S -f 2048; trap '' XFSZ; exec " +
                              report_command(results(), previous) + " --gnuplot " +
                              shell_quote(wrapper.string());
  result = run_command("bash -c " + shell_quote(limited), scratch("limited.log"));
  EXPECT_NE(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("File too large"), std::string::npos) << result.output;
  EXPECT_EQ(testing::files_under(previous), before);
}

// Rows that disagree with experiment.json: a duplicated row would count twice, a header-only
// table sent a NaN into gnuplot.
TEST_F(ReportEndToEnd, RowsMustAgreeWithTheSidecarAndTablesMustHaveRows) {
  const fs::path copy = scratch("disagreeing");
  fs::copy(results(), copy, fs::copy_options::recursive);
  fs::remove_all(copy / "report");
  // Rows are checked before checksums, so that a malformed row is named by its run's file.
  const fs::path run = copy / "e2e-primary" / "runs" / "ai1-set01";
  const fs::path table = run / "r2.csv.zst";
  const std::string original = read_text(table);
  const std::vector<std::string> lines = lines_of(original);
  write_text_atomically(table, original + lines[1] + "\n");
  CommandResult result = run_command(report_command(copy, scratch("d1")), scratch("d1.log"));
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find(table.string() + ": the row of run ai1-set01"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("appears twice"), std::string::npos) << result.output;

  // Every run's table a header only.
  for (const auto& entry : fs::directory_iterator(copy / "e2e-primary" / "runs")) {
    write_text_atomically(entry.path() / "r2.csv.zst", lines[0] + "\n");
  }
  result = run_command(report_command(copy, scratch("d2")), scratch("d2.log"));
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(
      result.output.find((copy / "e2e-primary" / "runs" / "*" / "r2.csv").string() + ": no rows"),
      std::string::npos)
      << result.output;

  fs::remove_all(copy / "e2e-primary");
  fs::copy(results() / "e2e-primary", copy / "e2e-primary", fs::copy_options::recursive);
  const fs::path runs = run / "runs.csv.zst";
  write_text_atomically(runs, lines_of(read_text(runs))[0] + "\n");
  result = run_command(report_command(copy, scratch("d3")), scratch("d3.log"));
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find("3 rows: expected one per run"), std::string::npos) << result.output;
}

// A copy of the results with `edit` applied to one file, then the report on it: its exit code
// and output. The copy is fresh each time.
CommandResult report_on_edited_copy(const fs::path& results, const fs::path& scratch,
                                    const std::string& name,
                                    const std::function<void(const fs::path&)>& edit) {
  const fs::path copy = scratch / ("copy-" + name);
  fs::remove_all(copy);
  fs::create_directories(scratch);
  fs::copy(results, copy, fs::copy_options::recursive);
  fs::remove_all(copy / "report");
  edit(copy);
  return run_command(report_command(copy, scratch / ("out-" + name)), scratch / ("log-" + name));
}

// Item: a rerun that failed, was interrupted or hit a full disk had replaced some run folders
// while the old tables stayed, and the report mixed the two batches (runs.csv 300 steps, the
// per-controller table "190 / 180"). The report now checks every file it reads against the
// checksums of experiment.json and run.json, and holds the folders' locks.
TEST_F(ReportEndToEnd, AFolderMixingTwoBatchesIsRefusedNamingTheFile) {
  // What such a rerun leaves: one run folder computed by another configuration.
  const fs::path other = scratch("other-batch");
  write_file_atomically(
      other / "a.json",
      testing::replace_first(kExperimentA, "\"max_transitions\": 200", "\"max_transitions\": 150"));
  ASSERT_EQ(run_command(shell_quote(ABCIRL_EXECUTABLE) + " run " +
                            shell_quote((other / "a.json").string()) + " --out " +
                            shell_quote((other / "results").string()) + " --shard 1/4 -q",
                        scratch("other.log"))
                .status,
            0);
  CommandResult result =
      report_on_edited_copy(results(), scratch("mixed"), "mixed", [&](const fs::path& copy) {
        fs::remove_all(copy / "e2e-primary" / "runs" / "ai1-set01");
        fs::copy(other / "results" / "e2e-primary" / "runs" / "ai1-set01",
                 copy / "e2e-primary" / "runs" / "ai1-set01", fs::copy_options::recursive);
      });
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find("e2e-primary/runs/ai1-set01/run.json: checksum"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("rerun `abcirl run`"), std::string::npos) << result.output;

  // A report during a run: the writer holds the folder's lock.
  const fs::path locked = scratch("locked");
  fs::copy(results(), locked, fs::copy_options::recursive);
  fs::remove_all(locked / "report");
  {
    const FolderLock writer(locked / "e2e-secondary", FolderLock::Mode::kExclusive);
    result = run_command(report_command(locked, scratch("locked-out")), scratch("locked.log"));
    EXPECT_EQ(result.status, 2) << result.output;
    EXPECT_NE(result.output.find("another abcirl process is writing"), std::string::npos)
        << result.output;
  }
  EXPECT_FALSE(fs::exists(scratch("locked-out")));
}

// Item: with one AI's rows removed from epsilon.csv gnuplot failed ("empty y range"); header-only
// tables gave exit 0 with every figure n/a; r2 = 1e308 was accepted; an r2.csv cut at a line
// boundary gave exit 0; a FIFO in place of r2.csv hung the report.
TEST_F(ReportEndToEnd, PartialOrInconsistentTablesAreRefusedNamingTheFile) {
  const fs::path work = scratch("partial");
  const auto lines_without = [](const std::string& text, const std::string& pattern) {
    std::string kept;
    for (const std::string& line : lines_of(text)) {
      if (line.find(pattern) == std::string::npos) kept += line + "\n";
    }
    return kept;
  };
  const auto edit = [](const std::string& file, const std::function<std::string(std::string)>& f) {
    return [file, f](const fs::path& copy) {
      // The plain or the compressed table, whichever is stored.
      const fs::path stored = stored_file(copy / file);
      write_file_atomically(stored, stored_bytes(stored, f(read_text(stored))));
    };
  };
  CommandResult result = report_on_edited_copy(
      results(), work, "epsilon",
      edit("e2e-primary/runs/ai2-set01/epsilon.csv",
           [&](const std::string& text) { return lines_without(text, "e2e-primary,2,"); }));
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find("epsilon.csv.zst: no row of run ai2-set01"), std::string::npos)
      << result.output;
  EXPECT_EQ(result.output.find("gnuplot"), std::string::npos) << result.output;

  for (const std::string table :
       {"runs/ai1-set01/scores.csv", "held_out.csv", "runs/ai1-set01/snapshots.csv",
        "runs/ai1-set01/attribution.csv"}) {
    result = report_on_edited_copy(results(), work, "header-" + table.substr(table.rfind('/') + 1),
                                   edit("e2e-primary/" + table, [](const std::string& text) {
                                     return text.substr(0, text.find('\n') + 1);
                                   }));
    EXPECT_EQ(result.status, 3) << table << "\n" << result.output;
    EXPECT_NE(result.output.find(table), std::string::npos) << result.output;
  }

  result = report_on_edited_copy(results(), work, "huge-r2",
                                 edit("e2e-primary/runs/ai1-set01/r2.csv", [](std::string text) {
                                   const std::size_t row = text.find('\n') + 1;
                                   const std::size_t end = text.find('\n', row);
                                   std::string line = text.substr(row, end - row);
                                   // Field 7 is r2 (docs/formats.md).
                                   std::size_t start = 0;
                                   for (int k = 0; k < 7; ++k) start = line.find(',', start) + 1;
                                   line.replace(start, line.find(',', start) - start, "1e308");
                                   return text.substr(0, row) + line + text.substr(end);
                                 }));
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find("'r2' = '1e308': expected an R-squared of at most 1"),
            std::string::npos)
      << result.output;

  result =
      report_on_edited_copy(results(), work, "cut-r2",
                            edit("e2e-primary/runs/ai1-set01/r2.csv", [](const std::string& text) {
                              return text.substr(0, text.rfind('\n', text.size() - 2) + 1);
                            }));
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find("e2e-primary/runs/ai1-set01/r2.csv.zst: checksum"),
            std::string::npos)
      << result.output;

  result = report_on_edited_copy(results(), work, "fifo", [](const fs::path& copy) {
    const fs::path table = copy / "e2e-primary" / "runs" / "ai1-set01" / "r2.csv.zst";
    fs::remove(table);
    ASSERT_EQ(::mkfifo(table.c_str(), 0600), 0);
  });
  EXPECT_EQ(result.status, 3) << result.output;
  EXPECT_NE(result.output.find("r2.csv.zst: a FIFO"), std::string::npos) << result.output;
}

// An environment variable set while the object lives (the children inherit it).
class ScopedVariable {
 public:
  ScopedVariable(std::string name, const std::string& value) : name_(std::move(name)) {
    if (const char* old = std::getenv(name_.c_str())) old_ = old;
    ::setenv(name_.c_str(), value.c_str(), 1);
  }
  ~ScopedVariable() {
    if (old_) {
      ::setenv(name_.c_str(), old_->c_str(), 1);
    } else {
      ::unsetenv(name_.c_str());
    }
  }
  ScopedVariable(const ScopedVariable&) = delete;
  ScopedVariable& operator=(const ScopedVariable&) = delete;

 private:
  std::string name_;
  std::optional<std::string> old_;
};

// Everything in `folder`, by name.
std::set<std::string> names_in(const fs::path& folder) {
  std::set<std::string> names;
  std::error_code missing;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, missing)) {
    names.insert(entry.path().filename().string());
  }
  return names;
}

std::vector<std::string> work_folders_in(const fs::path& out) {
  std::vector<std::string> found;
  std::error_code missing;
  for (const fs::directory_entry& entry : fs::directory_iterator(out, missing)) {
    if (entry.path().filename().string().rfind(".abcirl-report-work", 0) == 0) {
      found.push_back(entry.path().string());
    }
  }
  return found;
}

// Item: Ctrl-C on the report gave exit 1 ("exit status -1"), a killed report left its
// abcirl-report-XXXXXX folder in the system's temporary folder, and `--gnuplot ./mygnuplot`
// failed once the figures rendered from another folder.
TEST_F(ReportEndToEnd, InterruptedOrKilledReportsLeaveNothingAndExitAsDocumented) {
  // A gnuplot that hangs on the first figure.
  const fs::path slow = scratch("slow-gnuplot");
  write_file_atomically(slow,
                        "#!/bin/bash\n[ \"$1\" = --version ] && exec gnuplot --version\n"
                        "exec sleep 20\n");
  fs::permissions(slow, fs::perms::owner_all);
  // The children's system temporary folder is one of the test's own, so that what they leave
  // there (the report used to leave abcirl-report-XXXXXX) is seen.
  const fs::path temporary = scratch("tmp");
  fs::create_directories(temporary);
  const ScopedVariable tmpdir("TMPDIR", temporary.string());
  const fs::path target = scratch("interrupted-report");
  const std::vector<std::string> command = {
      ABCIRL_REPORT_EXECUTABLE, "--results", results().string(), "--out",
      target.string(),          "--gnuplot", slow.string()};
  for (const int signal : {SIGINT, SIGTERM}) {
    testing::ChildProcess report(command, scratch("interrupted.log"));
    const auto deadline = testing::Clock::now() + std::chrono::seconds(60);
    while (report.running() && work_folders_in(target).empty() &&
           testing::Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // gnuplot is running
    ASSERT_TRUE(report.running()) << report.log();
    const auto sent = testing::Clock::now();
    report.send(signal);
    EXPECT_EQ(report.wait(sent + std::chrono::seconds(30)), 130) << report.log();
    EXPECT_LT(std::chrono::duration<double>(testing::Clock::now() - sent).count(), 1.0);
    EXPECT_EQ(work_folders_in(target), std::vector<std::string>{});
    EXPECT_FALSE(fs::exists(target)) << "an empty output folder the report created is removed";
  }
  {
    testing::ChildProcess killed(command, scratch("killed.log"));
    const auto deadline = testing::Clock::now() + std::chrono::seconds(60);
    while (killed.running() && work_folders_in(target).empty() &&
           testing::Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    killed.send(SIGKILL);
    EXPECT_EQ(killed.wait(testing::Clock::now() + std::chrono::seconds(30)),
              testing::kKilledBySignal + SIGKILL);
    EXPECT_EQ(work_folders_in(target).size(), 1u) << "SIGKILL leaves its work folder, in out";
  }
  EXPECT_EQ(names_in(temporary), std::set<std::string>{}) << "the system's temporary folder";

  // The next report removes the killed one's work folder; a relative --gnuplot and a relative
  // --out work.
  const fs::path mine = scratch("bin");
  write_file_atomically(mine / "mygnuplot", "#!/bin/bash\nexec gnuplot \"$@\"\n");
  fs::permissions(mine / "mygnuplot", fs::perms::owner_all);
  const CommandResult next = run_command(
      "cd " + shell_quote(scratch("").string()) + " && " + shell_quote(ABCIRL_REPORT_EXECUTABLE) +
          " --results " + shell_quote(results().string()) + " --out " +
          shell_quote(target.filename().string()) + " -q --gnuplot ./bin/mygnuplot",
      scratch("next.log"));
  ASSERT_EQ(next.status, 0) << next.output;
  EXPECT_EQ(work_folders_in(target), std::vector<std::string>{});
  EXPECT_EQ(read_file(target / "REPORT.md"), read_file(out() / "REPORT.md"));
}

}  // namespace
}  // namespace abcirl::report

// The report's title, provenance header and the configurations of the appendix.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/format.h>
#include <abcirl/core/version.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/report.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
using namespace section_helpers;

// ---- Header ----------------------------------------------------------------------------------

std::string source_fingerprint_of(const ResultSet& results) {
  std::set<std::string> found;
  for (const ExperimentResults& experiment : results.experiments) {
    found.insert(experiment.source_fingerprint);
  }
  return found.size() == 1 ? *found.begin() : "mixed";
}

std::string version_of(const ResultSet& results) {
  std::set<std::string> found;
  for (const ExperimentResults& experiment : results.experiments) found.insert(experiment.version);
  return found.size() == 1 ? *found.begin() : "mixed";
}

std::string header_section(const ResultSet& results) {
  std::string text =
      "## Provenance\n\n"
      "**Regenerate** everything (build, simulate, infer, report): `bash scripts/reproduce.sh`. "
      "The report alone, from existing tables: "
      "`./build/reports/abcirl-report --results results --out reports`. Two regenerations from "
      "the same tables give byte-identical REPORT.md and figures. Wall-clock costs differ "
      "between reruns, so they are written to `COSTS.md` beside this report when it is "
      "regenerated and never committed; docs/performance.md holds measured ones.\n\n";
  const std::string source = source_fingerprint_of(results);
  text += "```text\nsource fingerprint: " + source +
          "\ninput fingerprint: " + results.input_fingerprint +
          "\nversion: " + version_of(results) + "\nreport generator: " + std::string(version()) +
          "\n```\n\n";
  text +=
      "`source fingerprint` and `version` are those the tables' sidecars (experiment.json) "
      "record for the code that produced them; `input fingerprint` hashes every file this "
      "report read except timings.csv; `report generator` is the version of the program "
      "that wrote this file.";
  if (source != "mixed" && source != std::string(source_fingerprint())) {
    text += " **The tables were produced by different code (" + source + ") than this generator (" +
            std::string(source_fingerprint()) + "): rerun `bash scripts/reproduce.sh`.**";
  }
  text += "\n\n";
  MarkdownTable experiments({{"experiment"},
                             {"description"},
                             {"runs", Align::kRight},
                             {"N", Align::kRight},
                             {"obstacle sets (seeds)"},
                             {"config fingerprint"},
                             {"source fingerprint"}});
  for (const ExperimentResults& experiment : results.experiments) {
    experiments.add_row(
        {experiment.name, experiment.description, std::to_string(experiment.runs.size()),
         experiment.max_transitions > 0 ? std::to_string(experiment.max_transitions) : "n/a",
         seed_ranges(experiment.seeds), code_span(experiment.config_fingerprint),
         code_span(experiment.source_fingerprint)});
  }
  text += experiments.render() + "\n";
  text +=
      "The configurations (the `config` of each experiment.json) and the per-AI tables are "
      "in [APPENDIX.md](APPENDIX.md).\n\n";
  text += "Methods, in the order the tables list them: " + code_span_list(results.methods) + ".";
  const std::vector<std::string> estimates = estimate_methods(results);
  const std::vector<std::string> posteriors = posterior_methods(results);
  std::vector<std::string> estimates_only;
  for (const std::string& method : estimates) {
    if (std::find(posteriors.begin(), posteriors.end(), method) == posteriors.end()) {
      estimates_only.push_back(code_span(method));
    }
  }
  if (!estimates_only.empty()) {
    text += ' ';  // not " " + ...: GCC 12 -Wrestrict false positive
    text += join(estimates_only) + " has pooled estimates only (section 6), no per-step posterior.";
  } else {
    text += " No pooled maximum-likelihood fit (`mle`) is in these tables.";
  }
  if (!results.ignored_folders.empty()) {
    text +=
        " Folders that are not experiment results were ignored: " + join(results.ignored_folders) +
        ".";
  }
  text += "\n\n";
  text +=
      "**How to read the tables.** Each row is a group of runs (one AI of one experiment, one "
      "per obstacle set) and each cell gives `median [Q1, Q3]` over those runs (quartiles by "
      "linear interpolation), `k/n` counts runs, and `n/a` marks a value that does not exist. "
      "Where the study separates the controllers, rows are split into the steps of the "
      "`primary` and the `secondary` controller (Experiment 1 has no secondary). R-squared is "
      "the multivariate R-squared on step vectors (docs/model.md 5); the study's measure, the "
      "\"maximum posterior predictive\", is the `predictive-mode` predictor; `map` (the most "
      "probable cell, in-sample) and `one-step-ahead` (the previous step's MAP cell, out of "
      "sample) are shown beside it.\n\n";
  return text;
}

std::string title_block() {
  return "# Reproduction report: inverse reinforcement learning by ABC for collision avoidance\n\n"
         "Generated by `abcirl-report` from the result tables alone (docs/formats.md); do not "
         "edit it by hand. It reproduces Carter and Lawhern, *Modeling Collision Avoidance "
         "Decisions by a Simulated Human-Autonomy Team* (the study), with the model that "
         "docs/model.md "
         "fixes, and sets the study's ABC kernels beside further ABC kernels and schemes and a "
         "likelihood baseline (Dvijotham and Todorov 2010). Per-AI tables and the "
         "configurations: [APPENDIX.md](APPENDIX.md).\n\n";
}

std::string configurations_appendix(const ResultSet& results) {
  std::string text = "## Configurations\n\nThe `config` of each experiment.json.\n\n";
  for (const ExperimentResults& experiment : results.experiments) {
    text += experiment.name + ":\n\n```json\n" + experiment.config_json + "\n```\n\n";
  }
  for (const ExperimentResults& sweep : results.sweeps) {
    text += sweep.name + ":\n\n```json\n" + sweep.config_json + "\n```\n\n";
  }
  return text;
}

}  // namespace abcirl::report

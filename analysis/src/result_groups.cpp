#include <algorithm>

#include <abcirl/analysis/result_groups.h>

namespace abcirl {
namespace {

template <typename T>
void add_unique(std::vector<T>& list, const T& value) {
  if (std::find(list.begin(), list.end(), value) == list.end()) list.push_back(value);
}

// Orders `found` as `reference` lists them (the set-wide order of first appearance).
std::vector<std::string> in_order(const std::vector<std::string>& reference,
                                  const std::vector<std::string>& found) {
  std::vector<std::string> ordered;
  for (const std::string& method : reference) {
    if (std::find(found.begin(), found.end(), method) != found.end()) ordered.push_back(method);
  }
  return ordered;
}

// Rows of one table of one AI (0: every AI), method and subset, in run order, that `keep`
// accepts.
template <typename Record, typename Keep>
std::vector<const Record*> group_rows(const std::vector<Record>& table, int ai,
                                      const std::string& method, const std::string& subset,
                                      Keep keep) {
  std::vector<const Record*> rows;
  for (const Record& row : table) {
    if (in_group(row, ai, method, subset) && keep(row)) {
      rows.push_back(&row);
    }
  }
  return rows;
}

// Epsilon and entropy rows of a run whose subset has no steps hold no distribution.
constexpr auto kHasSteps = [](const auto& row) { return row.n_steps > 0; };

}  // namespace

bool in_group(const MethodRow& row, int ai, const std::string& method, const std::string& subset) {
  return (ai == 0 || row.ai == ai) && row.method == method && row.subset == subset;
}

std::vector<std::string> posterior_methods(const ExperimentResults& experiment) {
  std::vector<std::string> found;
  for (const R2Record& row : experiment.r2) add_unique(found, row.method);
  return in_order(experiment.methods, found);
}

std::vector<std::string> posterior_methods(const ResultSet& results) {
  std::vector<std::string> found;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const R2Record& row : experiment.r2) add_unique(found, row.method);
  }
  return in_order(results.methods, found);
}

std::vector<std::string> estimate_methods(const ResultSet& results) {
  std::vector<std::string> found;
  for (const ExperimentResults& experiment : results.experiments) {
    for (const EstimateRecord& row : experiment.estimates) add_unique(found, row.method);
  }
  return in_order(results.methods, found);
}

std::vector<std::string> controller_subsets(const ExperimentResults& experiment) {
  std::vector<std::string> subsets;
  for (const std::string subset : {"primary", "secondary"}) {
    const bool any =
        std::any_of(experiment.r2.begin(), experiment.r2.end(),
                    [&](const R2Record& r) { return r.subset == subset && r.r2.has_value(); });
    if (any) subsets.push_back(subset);
  }
  return subsets;
}

std::vector<double> r2_values(const ExperimentResults& experiment, int ai,
                              const std::string& method, const std::string& subset,
                              const std::string& predictor) {
  std::vector<double> values;
  for (const R2Record& row : experiment.r2) {
    if (row.ai == ai && row.method == method && row.subset == subset &&
        row.predictor == predictor && row.r2) {
      values.push_back(*row.r2);
    }
  }
  return values;
}

std::vector<double> r2_values_any_ai(const ExperimentResults& experiment, int ai,
                                     const std::string& method, const std::string& subset,
                                     const std::string& predictor) {
  if (ai != 0) return r2_values(experiment, ai, method, subset, predictor);
  std::vector<double> values;
  for (const int each : experiment.ais) {
    const std::vector<double> part = r2_values(experiment, each, method, subset, predictor);
    values.insert(values.end(), part.begin(), part.end());
  }
  return values;
}

std::vector<double> r2_position_values(const ExperimentResults& experiment,
                                       const std::string& method, const std::string& subset,
                                       const std::string& predictor) {
  std::vector<double> values;
  for (const R2Record& row : experiment.r2) {
    if (row.method == method && row.subset == subset && row.predictor == predictor &&
        row.r2_positions) {
      values.push_back(*row.r2_positions);
    }
  }
  return values;
}

SharePoints r2_against_share(const ExperimentResults& experiment, int ai, const std::string& method,
                             const std::string& subset, const std::string& predictor) {
  SharePoints points;
  for (const R2Record& row : experiment.r2) {
    if (row.ai != ai || row.method != method || row.subset != subset ||
        row.predictor != predictor || !row.r2) {
      continue;
    }
    const auto run =
        std::find_if(experiment.runs.begin(), experiment.runs.end(),
                     [&](const RunRecord& r) { return r.ai == ai && r.set == row.set; });
    if (run == experiment.runs.end()) continue;
    points.share.push_back(run->primary_share);
    points.r2.push_back(*row.r2);
  }
  return points;
}

std::vector<const EpsilonRecord*> epsilon_rows(const ExperimentResults& experiment, int ai,
                                               const std::string& method,
                                               const std::string& subset) {
  return group_rows(experiment.epsilon, ai, method, subset, kHasSteps);
}

std::vector<const EntropyRecord*> entropy_rows(const ExperimentResults& experiment, int ai,
                                               const std::string& method,
                                               const std::string& subset) {
  return group_rows(experiment.entropy, ai, method, subset, kHasSteps);
}

std::vector<const EstimateRecord*> estimate_rows(const ExperimentResults& experiment, int ai,
                                                 const std::string& method,
                                                 const std::string& subset) {
  return group_rows(experiment.estimates, ai, method, subset,
                    [](const EstimateRecord&) { return true; });
}

std::vector<const RunRecord*> run_rows(const ExperimentResults& experiment, int ai) {
  std::vector<const RunRecord*> rows;
  for (const RunRecord& run : experiment.runs) {
    if (ai == 0 || run.ai == ai) rows.push_back(&run);
  }
  return rows;
}

std::vector<const ExperimentResults*> experiment_list(const ResultSet& results) {
  std::vector<const ExperimentResults*> list;
  for (const ExperimentResults& experiment : results.experiments) list.push_back(&experiment);
  return list;
}

}  // namespace abcirl

#include <algorithm>
#include <cmath>

#include <abcirl/core/format.h>
#include <abcirl/report/aggregate.h>
#include <abcirl/report/markdown.h>

namespace abcirl::report {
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
    if ((ai == 0 || row.ai == ai) && row.method == method && row.subset == subset && keep(row)) {
      rows.push_back(&row);
    }
  }
  return rows;
}

// Epsilon and entropy rows of a run whose subset has no steps hold no distribution.
constexpr auto kHasSteps = [](const auto& row) { return row.n_steps > 0; };

}  // namespace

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

std::string to_string(Metric metric) {
  switch (metric) {
    case Metric::kLogScore:
      return "log score";
    case Metric::kAngularError:
      return "angular error";
    case Metric::kInSampleLogScore:
      return "in-sample log score";
    case Metric::kHeldOutLogScore:
      return "held-out log score";
    case Metric::kHeldOutAngularError:
      return "held-out angular error";
    case Metric::kR2:
      return "R-squared (predictive-mode)";
  }
  return "?";
}

bool higher_is_better(Metric metric) {
  return metric != Metric::kAngularError && metric != Metric::kHeldOutAngularError;
}

std::map<std::pair<int, long long>, double> metric_by_run(const ExperimentResults& experiment,
                                                          int ai, const std::string& method,
                                                          const std::string& subset,
                                                          Metric metric) {
  std::map<std::pair<int, long long>, double> values;
  const auto keep = [&](const auto& row) {
    return (ai == 0 || row.ai == ai) && row.method == method && row.subset == subset;
  };
  switch (metric) {
    case Metric::kLogScore:
    case Metric::kAngularError:
    case Metric::kInSampleLogScore:
      for (const ScoreRecord& row : experiment.scores) {
        if (!keep(row)) continue;
        const std::optional<double>& value = metric == Metric::kLogScore ? row.log_score
                                             : metric == Metric::kAngularError
                                                 ? row.angular_error
                                                 : row.in_sample_log_score;
        if (value) values[{row.ai, row.set}] = *value;
      }
      break;
    case Metric::kHeldOutLogScore:
    case Metric::kHeldOutAngularError:
      for (const HeldOutRecord& row : experiment.held_out) {
        if (!keep(row)) continue;
        const std::optional<double>& value =
            metric == Metric::kHeldOutLogScore ? row.log_score : row.angular_error;
        if (value) values[{row.ai, row.set}] = *value;
      }
      break;
    case Metric::kR2:
      for (const R2Record& row : experiment.r2) {
        if (keep(row) && row.predictor == kMainPredictor && row.r2) {
          values[{row.ai, row.set}] = *row.r2;
        }
      }
      break;
  }
  return values;
}

std::vector<double> metric_values(const std::vector<const ExperimentResults*>& experiments, int ai,
                                  const std::string& method, const std::string& subset,
                                  Metric metric) {
  std::vector<double> values;
  for (const ExperimentResults* experiment : experiments) {
    for (const auto& [run, value] : metric_by_run(*experiment, ai, method, subset, metric)) {
      values.push_back(value);
    }
  }
  return values;
}

std::vector<std::string> scored_methods(const ExperimentResults& experiment, Metric metric) {
  std::vector<std::string> found;
  if (metric == Metric::kHeldOutLogScore || metric == Metric::kHeldOutAngularError) {
    for (const HeldOutRecord& row : experiment.held_out) add_unique(found, row.method);
  } else if (metric == Metric::kR2) {
    for (const R2Record& row : experiment.r2) add_unique(found, row.method);
  } else {
    for (const ScoreRecord& row : experiment.scores) add_unique(found, row.method);
  }
  return found;
}

std::optional<PairedDifference> compare_methods(
    const std::vector<const ExperimentResults*>& experiments, int ai, const std::string& a,
    const std::string& b, const std::string& subset, Metric metric) {
  std::vector<double> first, second;
  for (const ExperimentResults* experiment : experiments) {
    const auto values_a = metric_by_run(*experiment, ai, a, subset, metric);
    const auto values_b = metric_by_run(*experiment, ai, b, subset, metric);
    for (const auto& [run, value] : values_a) {
      const auto other = values_b.find(run);
      if (other == values_b.end()) continue;
      first.push_back(value);
      second.push_back(other->second);
    }
  }
  if (first.empty()) return std::nullopt;
  return paired_median_difference(first, second);
}

std::string format_difference(const PairedDifference& difference, int decimals) {
  const auto signed_text = [&](double value) {
    std::string text = format_fixed(value, decimals);
    if (text[0] != '-') text.insert(text.begin(), '+');
    return text;
  };
  return signed_text(difference.median_difference) + " [" + signed_text(difference.low) + ", " +
         signed_text(difference.high) + "]";
}

std::string direction_of(const PairedDifference& difference) {
  if (difference.low > 0.0) return "higher";
  if (difference.high < 0.0) return "lower";
  return "no difference";
}

std::vector<const ExperimentResults*> experiment_list(const ResultSet& results) {
  std::vector<const ExperimentResults*> list;
  for (const ExperimentResults& experiment : results.experiments) list.push_back(&experiment);
  return list;
}

std::string method_alias(const std::string& method) {
  if (method == kUniformBaseline) return "U";
  if (method == kTruthBaseline) return "T";
  if (method == "mle") return "MLE";
  if (method == "likelihood") return "LIK";
  if (method.rfind("fitted-exponential", 0) == 0) return "FE";
  std::string scheme = scheme_of(method);
  std::string alias;
  if (scheme == "grid") {
    alias = "G";
  } else if (scheme.rfind("windowed:w=", 0) == 0) {
    alias = scheme.substr(11);
    alias.insert(alias.begin(), 'W');  // not "W" + ...: GCC 12 -Wrestrict false positive
  } else {
    return method;
  }
  std::string kernel = kernel_of(method);
  if (kernel.empty()) return alias;
  std::string parameter;
  const std::size_t colon = kernel.find(':');
  if (colon != std::string::npos) {
    parameter = kernel.substr(kernel.find('=', colon) + 1);
    kernel = kernel.substr(0, colon);
  }
  if (kernel == "exponential") return alias + "-E" + (parameter.empty() ? "10" : parameter);
  if (kernel == "gaussian") return alias + "-G" + (parameter.empty() ? "" : "x" + parameter);
  if (kernel == "gaussian-variance") {
    return alias + "-GV" + (parameter.empty() ? "" : "x" + parameter);
  }
  return method;
}

std::string method_legend(const std::vector<std::string>& methods) {
  std::vector<std::string> parts;
  for (const std::string& method : methods) {
    const std::string alias = method_alias(method);
    std::string meaning = code_span(method);
    if (method == kUniformBaseline) meaning += " (baseline: the flat posterior)";
    if (method == kTruthBaseline) meaning += " (ceiling: the RL controller at the true theta)";
    if (method == "mle") meaning += " (pooled likelihood fit)";
    parts.push_back(alias == method ? meaning : code_span(alias) + " = " + meaning);
  }
  return join(parts);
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

EpsilonSummary summarize_epsilon(const std::vector<double>& probability) {
  EpsilonSummary summary;
  for (std::size_t eps = 0; eps < probability.size(); ++eps) {
    const double p = probability[eps];
    if (eps == 0) summary.p0 += p;
    if (eps <= 2) summary.p_le2 += p;
    if (eps > 90) summary.p_gt90 += p;
    summary.mean += static_cast<double>(eps) * p;
  }
  return summary;
}

std::vector<const EpsilonRecord*> epsilon_rows(const ExperimentResults& experiment, int ai,
                                               const std::string& method,
                                               const std::string& subset) {
  return group_rows(experiment.epsilon, ai, method, subset, kHasSteps);
}

std::vector<double> pooled_epsilon(const std::vector<const EpsilonRecord*>& rows) {
  double steps = 0.0;
  std::vector<double> pooled;
  for (const EpsilonRecord* row : rows) {
    if (pooled.empty()) pooled.assign(row->probability.size(), 0.0);
    const double weight = row->n_steps;
    for (std::size_t k = 0; k < pooled.size() && k < row->probability.size(); ++k) {
      pooled[k] += weight * row->probability[k];
    }
    steps += weight;
  }
  if (steps <= 0.0) return {};
  for (double& p : pooled) p /= steps;
  return pooled;
}

std::vector<const EntropyRecord*> entropy_rows(const ExperimentResults& experiment, int ai,
                                               const std::string& method,
                                               const std::string& subset) {
  return group_rows(experiment.entropy, ai, method, subset, kHasSteps);
}

std::vector<double> pooled_entropy_histogram(const std::vector<const EntropyRecord*>& rows) {
  std::vector<double> histogram;
  double steps = 0.0;
  for (const EntropyRecord* row : rows) {
    if (histogram.empty()) histogram.assign(row->histogram.size(), 0.0);
    for (std::size_t k = 0; k < histogram.size() && k < row->histogram.size(); ++k) {
      histogram[k] += row->histogram[k];
      steps += row->histogram[k];
    }
  }
  if (steps <= 0.0) return {};
  for (double& share : histogram) share /= steps;
  return histogram;
}

double share_of_steps_below(const std::vector<const EntropyRecord*>& rows, double bits) {
  const auto bins = static_cast<std::size_t>(std::lround(bits * 10.0));
  double below = 0.0;
  double steps = 0.0;
  for (const EntropyRecord* row : rows) {
    for (std::size_t k = 0; k < row->histogram.size(); ++k) {
      if (k < bins) below += row->histogram[k];
      steps += row->histogram[k];
    }
  }
  return steps > 0.0 ? below / steps : 0.0;
}

double pooled_near_max_share(const std::vector<const EntropyRecord*>& rows) {
  double near = 0.0;
  double steps = 0.0;
  for (const EntropyRecord* row : rows) {
    near += row->near_max_share * row->n_steps;
    steps += row->n_steps;
  }
  return steps > 0.0 ? near / steps : 0.0;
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

std::string format_parameter(double value) { return format_significant(value, 6); }

std::string experiment_title(const ExperimentResults& experiment) {
  if (!experiment.secondary_alpha) return experiment.name + " (no secondary)";
  return experiment.name + " (secondary alpha = " + format_parameter(*experiment.secondary_alpha) +
         ")";
}

}  // namespace abcirl::report

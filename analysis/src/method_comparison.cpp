#include <algorithm>
#include <limits>
#include <tuple>

#include <abcirl/analysis/method_comparison.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {
namespace {

template <typename T>
void add_unique(std::vector<T>& list, const T& value) {
  if (std::find(list.begin(), list.end(), value) == list.end()) list.push_back(value);
}

}  // namespace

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
  const auto keep = [&](const MethodRow& row) { return in_group(row, ai, method, subset); };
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
  // Keyed by the experiment's position, then AI and set: the pairs in experiment and run order.
  using RunKey = std::tuple<std::size_t, int, long long>;
  std::map<RunKey, double> values_a, values_b;
  for (std::size_t k = 0; k < experiments.size(); ++k) {
    for (const auto& [run, value] : metric_by_run(*experiments[k], ai, a, subset, metric)) {
      values_a[{k, run.first, run.second}] = value;
    }
    for (const auto& [run, value] : metric_by_run(*experiments[k], ai, b, subset, metric)) {
      values_b[{k, run.first, run.second}] = value;
    }
  }
  return paired_by_key(values_a, values_b);
}

Direction direction_of(const PairedDifference& difference) {
  if (difference.low > 0.0) return Direction::kHigher;
  if (difference.high < 0.0) return Direction::kLower;
  return Direction::kNoDifference;
}

DirectionCounts count_directions(const std::vector<const ExperimentResults*>& experiments,
                                 const std::vector<std::string>& methods,
                                 const std::string& reference, const std::string& subset,
                                 Metric metric) {
  DirectionCounts counts;
  for (const std::string& method : methods) {
    const auto difference = compare_methods(experiments, 0, method, reference, subset, metric);
    if (!difference) continue;
    switch (direction_of(*difference)) {
      case Direction::kHigher:
        ++counts.higher;
        break;
      case Direction::kLower:
        ++counts.lower;
        break;
      case Direction::kNoDifference:
        ++counts.no_difference;
        break;
    }
  }
  return counts;
}

std::string best_method(const std::vector<const ExperimentResults*>& experiments,
                        const std::vector<std::string>& methods, const std::string& subset,
                        Metric metric) {
  std::string best;
  double best_value = -std::numeric_limits<double>::infinity();
  for (const std::string& method : methods) {
    const auto value = median_or_none(metric_values(experiments, 0, method, subset, metric));
    if (!value) continue;
    const double signed_value = higher_is_better(metric) ? *value : -*value;
    if (signed_value > best_value) {
      best_value = signed_value;
      best = method;
    }
  }
  return best;
}

}  // namespace abcirl

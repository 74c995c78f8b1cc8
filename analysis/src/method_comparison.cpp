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

bool is_baseline(const std::string& method) {
  return method == kUniformBaseline || method == kPriorPredictiveBaseline ||
         method == kOracleBaseline || method == kTrueControllerBaseline;
}

std::string to_string(Metric metric) {
  switch (metric) {
    case Metric::kLogScore:
      return "log score";
    case Metric::kCrps:
      return "CRPS";
    case Metric::kModeError:
      return "mode error";
    case Metric::kHeldOutLogScore:
      return "held-out log score";
    case Metric::kHeldOutCrps:
      return "held-out CRPS";
    case Metric::kHeldOutModeError:
      return "held-out mode error";
    case Metric::kR2:
      return "R-squared (predictive-mode)";
  }
  return "?";
}

bool higher_is_better(Metric metric) {
  return metric == Metric::kLogScore || metric == Metric::kHeldOutLogScore || metric == Metric::kR2;
}

namespace {

bool held_out(Metric metric) {
  return metric == Metric::kHeldOutLogScore || metric == Metric::kHeldOutCrps ||
         metric == Metric::kHeldOutModeError;
}

const std::optional<double>& score_of(const ForecastScoreRecord& row, Metric metric) {
  switch (metric) {
    case Metric::kCrps:
    case Metric::kHeldOutCrps:
      return row.crps;
    case Metric::kModeError:
    case Metric::kHeldOutModeError:
      return row.mode_error;
    default:
      return row.log_score;
  }
}

}  // namespace

std::map<std::pair<int, long long>, double> metric_by_run(const ExperimentResults& experiment,
                                                          int ai, const std::string& method,
                                                          const std::string& subset,
                                                          Metric metric) {
  std::map<std::pair<int, long long>, double> values;
  const auto keep = [&](const MethodRow& row) { return in_group(row, ai, method, subset); };
  if (metric == Metric::kR2) {
    for (const R2Record& row : experiment.r2) {
      if (keep(row) && row.predictor == kMainPredictor && row.r2) {
        values[{row.ai, row.set}] = *row.r2;
      }
    }
  } else if (held_out(metric)) {
    for (const HeldOutRecord& row : experiment.held_out) {
      if (keep(row) && score_of(row, metric)) values[{row.ai, row.set}] = *score_of(row, metric);
    }
  } else {
    for (const ScoreRecord& row : experiment.scores) {
      if (keep(row) && score_of(row, metric)) values[{row.ai, row.set}] = *score_of(row, metric);
    }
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
  if (held_out(metric)) {
    for (const HeldOutRecord& row : experiment.held_out) add_unique(found, row.method);
  } else if (metric == Metric::kR2) {
    for (const R2Record& row : experiment.r2) add_unique(found, row.method);
  } else {
    for (const ScoreRecord& row : experiment.scores) add_unique(found, row.method);
  }
  return found;
}

std::set<std::tuple<std::size_t, int, long long>> repeated_runs(
    const std::vector<const ExperimentResults*>& experiments) {
  std::set<std::tuple<std::size_t, int, long long>> repeated;
  std::set<std::pair<int, std::string>> seen;
  for (std::size_t k = 0; k < experiments.size(); ++k) {
    for (const RunRecord& run : experiments[k]->runs) {
      if (run.trajectory_checksum.empty()) continue;
      if (!seen.insert({run.ai, run.trajectory_checksum}).second) {
        repeated.insert({k, run.ai, run.set});
      }
    }
  }
  return repeated;
}

namespace {

// Runs (AI, set) of one experiment where `a` and `b` forecast identically by construction on
// held-out data.
std::set<std::pair<int, long long>> identical_runs(const ExperimentResults& experiment,
                                                   const std::string& a, const std::string& b) {
  std::map<std::pair<int, long long>, std::string> origin_a, origin_b;
  for (const HeldOutRecord& row : experiment.held_out) {
    const std::string origin = row.identical_to.empty() ? row.method : row.identical_to;
    if (row.method == a) origin_a[{row.ai, row.set}] = origin;
    if (row.method == b) origin_b[{row.ai, row.set}] = origin;
  }
  std::set<std::pair<int, long long>> same;
  for (const auto& [run, origin] : origin_a) {
    const auto other = origin_b.find(run);
    if (other != origin_b.end() && other->second == origin) same.insert(run);
  }
  return same;
}

}  // namespace

std::optional<PairedDifference> compare_methods(
    const std::vector<const ExperimentResults*>& experiments, int ai, const std::string& a,
    const std::string& b, const std::string& subset, Metric metric) {
  // Keyed by the experiment's position, then AI and set: the pairs in experiment and run order.
  using RunKey = std::tuple<std::size_t, int, long long>;
  const std::set<RunKey> repeated = repeated_runs(experiments);
  std::map<RunKey, double> values_a, values_b;
  for (std::size_t k = 0; k < experiments.size(); ++k) {
    const std::set<std::pair<int, long long>> same = held_out(metric) && a != b
                                                         ? identical_runs(*experiments[k], a, b)
                                                         : std::set<std::pair<int, long long>>{};
    const auto kept = [&](const std::pair<int, long long>& run) {
      return !repeated.count({k, run.first, run.second}) && !same.count(run);
    };
    for (const auto& [run, value] : metric_by_run(*experiments[k], ai, a, subset, metric)) {
      if (kept(run)) values_a[{k, run.first, run.second}] = value;
    }
    for (const auto& [run, value] : metric_by_run(*experiments[k], ai, b, subset, metric)) {
      if (kept(run)) values_b[{k, run.first, run.second}] = value;
    }
  }
  return paired_by_key(values_a, values_b, [](const RunKey& key) { return std::get<2>(key); });
}

bool identical_by_construction(const std::vector<const ExperimentResults*>& experiments,
                               const std::string& a, const std::string& b) {
  bool any = false;
  for (const ExperimentResults* experiment : experiments) {
    const std::set<std::pair<int, long long>> same = identical_runs(*experiment, a, b);
    std::set<std::pair<int, long long>> both;
    std::set<std::pair<int, long long>> runs_a;
    for (const HeldOutRecord& row : experiment->held_out) {
      if (row.method == a) runs_a.insert({row.ai, row.set});
    }
    for (const HeldOutRecord& row : experiment->held_out) {
      if (row.method == b && runs_a.count({row.ai, row.set})) both.insert({row.ai, row.set});
    }
    if (both.empty()) continue;
    if (same != both) return false;
    any = true;
  }
  return any;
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

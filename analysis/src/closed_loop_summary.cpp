#include <algorithm>
#include <map>
#include <random>
#include <stdexcept>

#include <abcirl/analysis/closed_loop_summary.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {

std::optional<ClusterMean> cluster_bootstrap_mean(std::span<const double> values,
                                                  std::span<const long long> clusters,
                                                  std::uint64_t seed, int resamples) {
  if (values.size() != clusters.size()) {
    throw std::invalid_argument("cluster bootstrap: sizes differ");
  }
  if (values.empty()) return std::nullopt;
  if (resamples < 1) throw std::invalid_argument("cluster bootstrap: resamples < 1");
  // Each cluster's sum and count, in order of the clusters' first appearance.
  std::vector<long long> names;
  std::vector<double> sums;
  std::vector<int> counts;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const auto found = std::find(names.begin(), names.end(), clusters[k]);
    const auto index = static_cast<std::size_t>(found - names.begin());
    if (found == names.end()) {
      names.push_back(clusters[k]);
      sums.push_back(0.0);
      counts.push_back(0);
    }
    sums[index] += values[k];
    ++counts[index];
  }
  ClusterMean result;
  result.values = static_cast<int>(values.size());
  result.clusters = static_cast<int>(names.size());
  result.mean = mean(values);
  const std::size_t n = names.size();
  std::mt19937_64 generator(seed);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& resampled : means) {
    double sum = 0.0;
    int count = 0;
    for (std::size_t draw = 0; draw < n; ++draw) {
      const double u = static_cast<double>(generator() >> 11) * 0x1.0p-53;
      const std::size_t c = std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)));
      sum += sums[c];
      count += counts[c];
    }
    resampled = sum / count;
  }
  result.low = quantile(means, 0.025);
  result.high = quantile(means, 0.975);
  return result;
}

namespace {

struct Samples {
  std::vector<double> values;
  std::vector<long long> sets;
  void add(double value, long long set) {
    values.push_back(value);
    sets.push_back(set);
  }
  std::optional<ClusterMean> mean() const { return cluster_bootstrap_mean(values, sets); }
};

struct ModelSamples {
  ClosedLoopRow row;
  Samples goals, collisions, first_goal, near, far;
};

}  // namespace

ClosedLoopSummary summarize_closed_loop(const std::vector<ClosedLoopRecord>& records) {
  std::map<std::pair<int, long long>, const ClosedLoopRecord*> observed;
  for (const ClosedLoopRecord& record : records) {
    if (record.policy == "observed") observed[{record.ai, record.set}] = &record;
  }
  ModelSamples own;
  own.row.method = "demonstrator";
  own.row.policy = "observed";
  std::vector<ModelSamples> models;
  for (const ClosedLoopRecord& record : records) {
    const auto found = observed.find({record.ai, record.set});
    if (found == observed.end()) continue;
    const ClosedLoopRecord& base = *found->second;
    if (&record == &base) {
      ++own.row.runs;
      own.row.seeds = 1;
      if (base.goals_collected) own.goals.add(*base.goals_collected, base.set);
      if (base.collisions) own.collisions.add(*base.collisions, base.set);
      if (base.first_goal_steps) own.first_goal.add(*base.first_goal_steps, base.set);
      continue;
    }
    auto model = std::find_if(models.begin(), models.end(), [&](const ModelSamples& m) {
      return m.row.method == record.method && m.row.policy == record.policy;
    });
    if (model == models.end()) {
      models.push_back({});
      model = models.end() - 1;
      model->row.method = record.method;
      model->row.policy = record.policy;
    }
    ++model->row.runs;
    model->row.seeds = std::max(model->row.seeds, record.seeds);
    if (record.goals_collected && base.goals_collected) {
      model->goals.add(*record.goals_collected - *base.goals_collected, record.set);
    }
    if (record.collisions && base.collisions) {
      model->collisions.add(*record.collisions - *base.collisions, record.set);
    }
    if (record.seeds > 0 && record.first_goal_seeds == 0) ++model->row.first_goal_missed;
    if (record.first_goal_steps && base.first_goal_steps) {
      model->first_goal.add(*record.first_goal_steps - *base.first_goal_steps, record.set);
    }
    if (record.distance_100) model->near.add(*record.distance_100, record.set);
    if (record.distance_500) model->far.add(*record.distance_500, record.set);
  }
  ClosedLoopSummary summary;
  const auto finish = [](ModelSamples& samples) {
    samples.row.goals = samples.goals.mean();
    samples.row.collisions = samples.collisions.mean();
    samples.row.first_goal = samples.first_goal.mean();
    samples.row.distance_100 = samples.near.mean();
    samples.row.distance_500 = samples.far.mean();
    return samples.row;
  };
  summary.observed = finish(own);
  for (ModelSamples& model : models) summary.models.push_back(finish(model));
  return summary;
}

}  // namespace abcirl

#include <algorithm>

#include <abcirl/core/random.h>
#include <abcirl/evaluation/scores.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {

std::string_view to_string(Subset subset) {
  switch (subset) {
    case Subset::kAll:
      return "all";
    case Subset::kPrimary:
      return "primary";
    case Subset::kSecondary:
      return "secondary";
  }
  return "?";
}

bool contains(Subset subset, ControllerRole role) {
  return subset == Subset::kAll ||
         (subset == Subset::kPrimary) == (role == ControllerRole::kPrimary);
}

std::uint64_t name_seed(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ULL;
  }
  return hash;
}

ForecastScorer::ForecastScorer(std::string name) : generator_(name_seed(name)) {
  scores_.name = std::move(name);
}

StepScore ForecastScorer::add(const HeadingForecast& forecast, const Transition& transition) {
  ForecastScoreSums step;
  step.add(forecast, transition.heading, portable_uniform(generator_));
  StepScore score{forecast.mode(), step.log_score, step.crps, std::nullopt};
  const ForecastTemperature& temperature = forecast.temperature();
  if (temperature.known()) {
    score.temperature = temperature.value;
    if (scores_.temperature_name.empty()) scores_.temperature_name = temperature.name;
  }
  for (const Subset subset : kSubsets) {
    if (!contains(subset, transition.controller)) continue;
    const auto s = static_cast<std::size_t>(subset);
    scores_.subsets[s].add(step);
    if (score.temperature) temperatures_[s].push_back(*score.temperature);
  }
  return score;
}

ForecastScores ForecastScorer::finish() const {
  ForecastScores result = scores_;
  for (std::size_t s = 0; s < temperatures_.size(); ++s) {
    if (!temperatures_[s].empty()) result.temperature[s] = median(temperatures_[s]);
  }
  return result;
}

}  // namespace abcirl

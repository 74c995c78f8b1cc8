#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <abcirl/abc/forecast_scores.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// Which steps a metric covers (docs/model.md 5): all, or those of one controller.
enum class Subset : int { kAll = 0, kPrimary = 1, kSecondary = 2 };
inline constexpr std::array<Subset, 3> kSubsets = {Subset::kAll, Subset::kPrimary,
                                                   Subset::kSecondary};
std::string_view to_string(Subset subset);
bool contains(Subset subset, ControllerRole role);

/// One step's scores of a forecast (docs/formats.md, steps/<method>.csv).
struct StepScore {
  int mode = 0;            ///< the forecast's most probable heading
  double log_score = 0.0;  ///< log q_t(h_t), nats
  double crps = 0.0;       ///< circular CRPS, degrees
  std::optional<double> temperature;
};

/// One forecaster's scores over a run (scores.csv): per subset the sums of the step scores and
/// the median of the temperature its forecasts used (docs/model.md 5).
struct ForecastScores {
  std::string name;                          ///< method label or baseline name
  std::array<ForecastScoreSums, 3> subsets;  ///< by Subset
  std::string temperature_name;              ///< gamma, s or beta; empty when none was given
  std::array<std::optional<double>, 3> temperature;  ///< by Subset
};

/// Scores the forecasts of one method or baseline along a run. The PIT's uniform draws come
/// from a std::mt19937_64 of its own, seeded with the FNV-1a hash of `name` (portable draws,
/// docs/model.md 1), so they do not depend on the other forecasters or the thread count.
class ForecastScorer {
 public:
  explicit ForecastScorer(std::string name);
  /// Scores `forecast` against the observed `transition`.
  StepScore add(const HeadingForecast& forecast, const Transition& transition);
  ForecastScores finish() const;
  const std::string& name() const { return scores_.name; }

 private:
  ForecastScores scores_;
  std::array<std::vector<double>, 3> temperatures_;
  std::mt19937_64 generator_;
};

/// The 64-bit FNV-1a hash of `text` (the PIT generators' seeds).
std::uint64_t name_seed(std::string_view text);

}  // namespace abcirl

#pragma once

#include <cstdint>
#include <random>
#include <string_view>

#include <abcirl/controllers/apf_controller.h>

namespace abcirl {

/// How the secondary controller takes over (docs/model.md 3).
enum class TakeoverRule {
  /// The study's rule (Experiments 2 and 3): at a free decision with an obstacle within the
  /// trigger distance the secondary engages, surely, for exactly `engaged_steps` decisions.
  kEngaged,
  /// A stochastic rule (Experiment 4): at a free decision with an obstacle within the trigger
  /// distance the secondary engages with probability `hazard`, for a dwell drawn uniformly
  /// from `dwell_min`..`dwell_max` decisions.
  kHazard,
};

/// "engaged" or "hazard"; InputError for anything else.
TakeoverRule parse_takeover_rule(std::string_view name);
std::string_view to_string(TakeoverRule rule);

/// When the secondary controller takes over (docs/model.md 3, Experiments 2 to 4).
struct SwitchingOptions {
  TakeoverRule rule = TakeoverRule::kEngaged;
  double trigger_distance = 1.0;  ///< a takeover may start when min_j |x - o_j| < this
  int engaged_steps = 10;         ///< kEngaged: decisions the secondary makes once engaged
  double hazard = 0.35;           ///< kHazard: P(takeover) at a free decision within the trigger
  int dwell_min = 4;              ///< kHazard: the dwell is uniform on dwell_min..dwell_max
  int dwell_max = 18;
  std::uint64_t seed = 1;  ///< kHazard: the draws come from std::mt19937_64(seed)
};

/// A primary APF controller that hands over to a secondary APF controller near obstacles, as
/// a human briefly would (report section 2.4). Stateful: use one object per run.
class SwitchingController : public Policy {
 public:
  SwitchingController(FieldParameters primary, FieldParameters secondary,
                      SwitchingOptions options = {});
  Decision decide(const DecisionContext& context) override;

 private:
  ApfController primary_;
  ApfController secondary_;
  SwitchingOptions options_;
  std::mt19937_64 generator_;
  int remaining_secondary_ = 0;  ///< secondary decisions still owed in the current takeover
};

}  // namespace abcirl

#include <cmath>
#include <string>

#include <abcirl/controllers/switching_controller.h>
#include <abcirl/core/error.h>
#include <abcirl/core/random.h>

namespace abcirl {

TakeoverRule parse_takeover_rule(std::string_view name) {
  if (name == "engaged") return TakeoverRule::kEngaged;
  if (name == "hazard") return TakeoverRule::kHazard;
  throw InputError(
      describe_bad_value("secondary", "rule", "'" + std::string(name) + "'", "engaged or hazard"));
}

std::string_view to_string(TakeoverRule rule) {
  return rule == TakeoverRule::kEngaged ? "engaged" : "hazard";
}

SwitchingController::SwitchingController(FieldParameters primary, FieldParameters secondary,
                                         SwitchingOptions options)
    : primary_(primary, ControllerRole::kPrimary),
      secondary_(secondary, ControllerRole::kSecondary),
      options_(options),
      generator_(options.seed) {}

Decision SwitchingController::decide(const DecisionContext& context) {
  if (remaining_secondary_ == 0 &&
      nearest_obstacle_distance(context.position, context.obstacles) < options_.trigger_distance) {
    if (options_.rule == TakeoverRule::kEngaged) {
      remaining_secondary_ = options_.engaged_steps;
    } else if (portable_uniform(generator_) < options_.hazard) {
      // Two portable draws at most per decision, in this order (docs/model.md 3): whether
      // the takeover starts, then its dwell.
      const int span = options_.dwell_max - options_.dwell_min + 1;
      remaining_secondary_ =
          options_.dwell_min +
          static_cast<int>(std::floor(static_cast<double>(span) * portable_uniform(generator_)));
    }
  }
  if (remaining_secondary_ > 0) {
    --remaining_secondary_;
    return secondary_.decide(context);
  }
  return primary_.decide(context);
}

}  // namespace abcirl

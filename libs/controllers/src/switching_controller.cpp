#include <abcirl/controllers/switching_controller.h>

namespace abcirl {

SwitchingController::SwitchingController(FieldParameters primary, FieldParameters secondary,
                                         SwitchingOptions options)
    : primary_(primary, ControllerRole::kPrimary),
      secondary_(secondary, ControllerRole::kSecondary),
      options_(options) {}

Decision SwitchingController::decide(const DecisionContext& context) {
  if (remaining_secondary_ == 0 &&
      nearest_obstacle_distance(context.position, context.obstacles) < options_.trigger_distance) {
    remaining_secondary_ = options_.engaged_steps;
  }
  if (remaining_secondary_ > 0) {
    --remaining_secondary_;
    return secondary_.decide(context);
  }
  return primary_.decide(context);
}

}  // namespace abcirl

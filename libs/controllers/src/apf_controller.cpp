#include <abcirl/controllers/apf_controller.h>

namespace abcirl {

int apf_heading(const Vec2& position, const Points& obstacles, const Vec2& goal,
                const FieldParameters& parameters) {
  const Vec2 direction = -value_gradient(position, obstacles, goal, parameters);
  if (direction.squaredNorm() > 0.0) return heading_of(direction);
  const Vec2 to_goal = goal - position;
  // At the goal itself any heading is as good; 360 (due +x) keeps the result defined.
  return to_goal.squaredNorm() > 0.0 ? heading_of(to_goal) : kHeadingCount;
}

Decision ApfController::decide(const DecisionContext& context) {
  return {apf_heading(context.position, context.obstacles, context.goal, parameters_), role_};
}

}  // namespace abcirl

#include <cassert>
#include <memory>
#include <random>

#include <abcirl/closed_loop/closed_loop.h>
#include <abcirl/controllers/rl_controller.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/likelihood/lmdp_policy.h>

namespace abcirl {
namespace {

// The controller of one role, deterministic (RL) or the LMDP policy with its own draws.
std::unique_ptr<Policy> make_policy(const FittedController& controller, std::uint64_t seed,
                                    ControllerRole role, FieldEvaluation field_evaluation) {
  if (!controller.beta) return std::make_unique<RlController>(controller.theta, field_evaluation);
  // std::seed_seq's mixing is specified by the standard: portable.
  std::seed_seq mix{seed, static_cast<std::uint64_t>(role)};
  std::mt19937_64 generator(mix);
  return std::make_unique<LmdpPolicy>(controller.theta, *controller.beta, generator(),
                                      field_evaluation);
}

// The fitted primary and, when fitted, the secondary with the takeover rule of docs/model.md 3
// (the same rule as SwitchingController, over any two policies).
class FittedPolicy : public Policy {
 public:
  FittedPolicy(const FittedModel& model, std::uint64_t seed, FieldEvaluation field_evaluation)
      : primary_(make_policy(model.primary, seed, ControllerRole::kPrimary, field_evaluation)),
        switching_(model.switching) {
    if (model.secondary) {
      secondary_ =
          make_policy(*model.secondary, seed, ControllerRole::kSecondary, field_evaluation);
    }
  }

  Decision decide(const DecisionContext& context) override {
    if (secondary_ && remaining_secondary_ == 0 &&
        nearest_obstacle_distance(context.position, context.obstacles) <
            switching_.trigger_distance) {
      remaining_secondary_ = switching_.engaged_steps;
    }
    if (remaining_secondary_ > 0) {
      --remaining_secondary_;
      return {secondary_->decide(context).heading, ControllerRole::kSecondary};
    }
    return {primary_->decide(context).heading, ControllerRole::kPrimary};
  }

 private:
  std::unique_ptr<Policy> primary_;
  std::unique_ptr<Policy> secondary_;
  SwitchingOptions switching_;
  int remaining_secondary_ = 0;
};

}  // namespace

bool FittedModel::stochastic() const {
  return primary.beta.has_value() || (secondary && secondary->beta.has_value());
}

Trajectory run_forward(const Trajectory& observed, const FittedModel& model,
                       const WorldOptions& world, std::uint64_t seed,
                       FieldEvaluation field_evaluation) {
  assert(!world.goals.empty());
  FittedPolicy policy(model, seed, field_evaluation);
  Trajectory run;
  run.initial_obstacles = observed.initial_obstacles;
  run.transitions.reserve(observed.transitions.size());
  run.obstacles.reserve(observed.obstacles.size());
  Vec2 position =
      observed.transitions.empty() ? world.robot_start : observed.transitions.front().position;
  std::size_t goal = 0;
  for (int t = 0; t < observed.size() && goal < world.goals.size(); ++t) {
    if (t % 256 == 0) throw_if_interrupted();
    const Points& obstacles = observed.obstacles[static_cast<std::size_t>(t)];
    const Decision decision = policy.decide({t, position, obstacles, world.goals[goal]});
    const Vec2 next = position + kStepLength * heading_vector(decision.heading);
    run.transitions.push_back(
        {t, position, next, decision.heading, world.goals[goal], decision.controller});
    run.obstacles.push_back(obstacles);
    if ((next - world.goals[goal]).norm() < world.goal_radius) ++goal;
    position = next;
  }
  return run;
}

Behaviour behaviour_of(const Trajectory& trajectory, const WorldOptions& world) {
  const RunSummary summary = summarize(trajectory, world);
  Behaviour behaviour{summary.steps, summary.goals_collected, std::nullopt, summary.collisions};
  for (int k = 0; k < trajectory.size(); ++k) {
    const Transition& step = trajectory.transitions[static_cast<std::size_t>(k)];
    if ((step.next_position - step.goal).norm() < world.goal_radius) {
      behaviour.first_goal_steps = k + 1;
      break;
    }
  }
  return behaviour;
}

std::optional<double> mean_distance_to_path(const Trajectory& simulated, const Trajectory& observed,
                                            int window) {
  if (window <= 0 || simulated.size() < window || observed.size() < window) return std::nullopt;
  double sum = 0.0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(window); ++k) {
    sum += (simulated.transitions[k].next_position - observed.transitions[k].next_position).norm();
  }
  return sum / window;
}

ClosedLoopResult closed_loop(const Trajectory& observed, const FittedModel& model,
                             const WorldOptions& world, int seeds, std::uint64_t first_seed,
                             FieldEvaluation field_evaluation, Trajectory* first_path) {
  ClosedLoopResult result;
  result.seeds = model.stochastic() ? std::max(seeds, 1) : 1;
  double first_goal_sum = 0.0, short_sum = 0.0, long_sum = 0.0;
  bool short_known = true, long_known = true;
  for (int k = 0; k < result.seeds; ++k) {
    Trajectory run = run_forward(observed, model, world, first_seed + static_cast<std::uint64_t>(k),
                                 field_evaluation);
    const Behaviour behaviour = behaviour_of(run, world);
    result.goals_collected += behaviour.goals_collected;
    result.collisions += behaviour.collisions;
    if (behaviour.first_goal_steps) {
      ++result.first_goal_seeds;
      first_goal_sum += *behaviour.first_goal_steps;
    }
    const std::optional<double> near = mean_distance_to_path(run, observed, kShortWindow);
    const std::optional<double> far = mean_distance_to_path(run, observed, kLongWindow);
    short_known = short_known && near.has_value();
    long_known = long_known && far.has_value();
    if (near) short_sum += *near;
    if (far) long_sum += *far;
    if (k == 0 && first_path) *first_path = std::move(run);
  }
  result.goals_collected /= result.seeds;
  result.collisions /= result.seeds;
  if (result.first_goal_seeds > 0)
    result.first_goal_steps = first_goal_sum / result.first_goal_seeds;
  if (short_known) result.distance_100 = short_sum / result.seeds;
  if (long_known) result.distance_500 = long_sum / result.seeds;
  return result;
}

}  // namespace abcirl

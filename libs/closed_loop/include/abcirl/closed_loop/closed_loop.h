#pragma once

#include <cstdint>
#include <optional>

#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/world/simulation.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

/// One fitted controller: the RL controller at `theta` (docs/model.md 3, deterministic), or,
/// with `beta`, the LMDP's stochastic optimal policy at (theta, beta) (docs/model.md 6).
struct FittedController {
  FieldParameters theta;
  std::optional<double> beta;
};

/// A fitted model of a demonstrator: its primary controller and, for runs with takeovers, a
/// secondary that engages by the rule of docs/model.md 3 (the trigger distance and the engaged
/// steps of `switching`).
struct FittedModel {
  FittedController primary;
  std::optional<FittedController> secondary;
  SwitchingOptions switching;

  /// True when some controller is the LMDP policy (its runs depend on the seed).
  bool stochastic() const;
};

/// The model run forward from the start of `observed` on the observed obstacles: at step t it
/// decides on x_t (its own), the obstacles O_t of the observed step t and its own current goal
/// (world.goals, collected as docs/model.md 1 says), for as many steps as `observed` has or
/// until its last goal. Obstacles do not react to the robot, so replaying O_t is exactly the
/// run on the same obstacle set (also for recorded data, which has no initial state). The LMDP
/// policy's draws come from std::mt19937_64 seeded through std::seed_seq{seed, role} (both
/// specified by the standard, so portable) with portable uniforms (core/random.h). Polls the
/// interrupt flag every 256 steps (Interrupted).
Trajectory run_forward(const Trajectory& observed, const FittedModel& model,
                       const WorldOptions& world, std::uint64_t seed,
                       FieldEvaluation field_evaluation = FieldEvaluation::kFast);

/// What a run did (docs/model.md 1 and 5).
struct Behaviour {
  int steps = 0;
  int goals_collected = 0;
  /// Transitions up to and including the one that collected the first goal; empty when no
  /// goal was collected.
  std::optional<int> first_goal_steps;
  int collisions = 0;  ///< decisions with an obstacle nearer than world.collision_radius
};

/// The behaviour of a trajectory, simulated or observed, by the rules of `world`.
Behaviour behaviour_of(const Trajectory& trajectory, const WorldOptions& world);

/// Mean over the first `window` steps of the distance between the simulated and the observed
/// positions after each step (|x'_t - x'_obs,t|, the same step t): how far the run strays
/// from the observed path. Empty when either trajectory has fewer than `window` steps.
std::optional<double> mean_distance_to_path(const Trajectory& simulated, const Trajectory& observed,
                                            int window);

/// A model's closed-loop behaviour on one run, averaged over its seeds.
struct ClosedLoopResult {
  int seeds = 0;
  double goals_collected = 0.0;  ///< mean over seeds
  /// Mean over the seeds that collected a goal; empty when none did.
  std::optional<double> first_goal_steps;
  int first_goal_seeds = 0;  ///< seeds that collected a goal
  double collisions = 0.0;   ///< mean over seeds
  /// mean_distance_to_path over the first 100 and 500 steps, mean over seeds.
  std::optional<double> distance_100;
  std::optional<double> distance_500;
};

/// Windows of ClosedLoopResult's distances, in steps.
inline constexpr int kShortWindow = 100;
inline constexpr int kLongWindow = 500;

/// run_forward() `seeds` times (seed k = first_seed + k; a deterministic model once) and the
/// behaviour averaged over them. `first_path`, when given, receives the run of the first seed.
ClosedLoopResult closed_loop(const Trajectory& observed, const FittedModel& model,
                             const WorldOptions& world, int seeds, std::uint64_t first_seed,
                             FieldEvaluation field_evaluation = FieldEvaluation::kFast,
                             Trajectory* first_path = nullptr);

}  // namespace abcirl

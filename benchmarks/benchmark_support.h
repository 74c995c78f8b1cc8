#pragma once

#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/world/simulation.h>

namespace abcirl::benchmarks {

/// The realistic states every benchmark evaluates: AI 1 (sigma 0.55, alpha 0.72; docs/model.md 3,
/// Table 1), Experiment 1, obstacle set 1, simulated once per process. The obstacles spread
/// out from the 40 x 40 start square towards the 50-unit wrap disc over the run, so the
/// number of obstacles near the robot (and with it the cost of a step) varies along it.
inline const Trajectory& simulated_run() {
  static const Trajectory run = [] {
    ApfController controller({0.55, 0.72});
    return simulate(WorldOptions{}, generate_obstacle_set(1), controller);
  }();
  return run;
}

/// The same AI and obstacle set in Experiment 2: a secondary controller with alpha = 1 takes
/// over for 10 steps near obstacles (docs/model.md 3), so the run has both controllers' steps.
inline const Trajectory& switching_run() {
  static const Trajectory run = [] {
    SwitchingController controller({0.55, 0.72}, {0.55, 1.0});
    return simulate(WorldOptions{}, generate_obstacle_set(1), controller);
  }();
  return run;
}

}  // namespace abcirl::benchmarks

#include "lmdp_samples.h"

#include <cmath>

#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/world/obstacles.h>
#include <abcirl/world/simulation.h>

namespace abcirl::testing {

const Trajectory& ai1_run() {
  static const Trajectory run = [] {
    ApfController controller({0.55, 0.72});
    return simulate(WorldOptions{}, generate_obstacle_set(1), controller);
  }();
  return run;
}

double portable_uniform(std::mt19937_64& generator) {
  return static_cast<double>(generator() >> 11) * 0x1.0p-53;
}

int draw_heading(const Eigen::VectorXd& log_policy, std::mt19937_64& generator) {
  const double u = portable_uniform(generator);
  double cumulative = 0.0;
  for (int h = 1; h <= kHeadingCount; ++h) {
    cumulative += std::exp(log_policy(h - 1));
    if (u < cumulative) return h;
  }
  return kHeadingCount;
}

Trajectory first_steps(int count) {
  const Trajectory& run = ai1_run();
  Trajectory part;
  part.transitions.assign(run.transitions.begin(), run.transitions.begin() + count);
  part.obstacles.assign(run.obstacles.begin(), run.obstacles.begin() + count);
  return part;
}

std::vector<int> spread_steps(int count, int total) {
  std::vector<int> steps;
  for (int k = 0; k < count; ++k) {
    steps.push_back(static_cast<int>(static_cast<long long>(k) * total / count));
  }
  return steps;
}

Trajectory resample_headings(const Trajectory& run, const std::vector<int>& steps,
                             const FieldParameters& theta, double beta, std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  const BoundaryFieldEvaluator evaluator({theta.sigma});
  BoundaryFields fields;
  Eigen::VectorXd log_policy;
  Trajectory sample;
  for (const int index : steps) {
    Transition step = run.transitions[static_cast<std::size_t>(index)];
    const Points& obstacles = run.obstacles[static_cast<std::size_t>(index)];
    evaluator.evaluate(step.position, obstacles, step.goal, fields);
    lmdp_log_policy(fields.repulsive.col(0), fields.attractive, lmdp_weights(theta.alpha, beta),
                    log_policy);
    const int heading = draw_heading(log_policy, generator);
    step.t = sample.size();
    step.heading = heading;
    step.next_position = step.position + kStepLength * heading_vector(heading);
    sample.transitions.push_back(step);
    sample.obstacles.push_back(obstacles);
  }
  return sample;
}

}  // namespace abcirl::testing

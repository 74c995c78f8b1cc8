#include "switching_samples.h"

#include <cmath>
#include <random>

#include "lmdp_samples.h"
#include <abcirl/abc/prior.h>
#include <abcirl/abc/simulator.h>
#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/likelihood/lmdp_likelihood.h>

namespace abcirl::testing {

Trajectory sample_switching(const Trajectory& run, int steps, const LmdpController& primary,
                            const LmdpController& secondary, const ChainParameters& chain,
                            std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  const BoundaryFieldEvaluator evaluator({primary.theta.sigma, secondary.theta.sigma});
  BoundaryFields fields;
  Eigen::VectorXd log_policy;
  Trajectory sample;
  int remaining = 0;  // engaged: secondary decisions still owed
  bool in_secondary = false;
  for (int t = 0; t < steps; ++t) {
    const double u_chain = portable_uniform(generator);
    if (chain.model == DwellModel::kEngaged) {
      if (remaining == 0 && u_chain < chain.onset) remaining = chain.dwell;
      in_secondary = remaining > 0;
      if (remaining > 0) --remaining;
    } else {
      in_secondary = in_secondary ? u_chain >= chain.release : u_chain < chain.onset;
    }
    Transition step = run.transitions[static_cast<std::size_t>(t)];
    const Points& obstacles = run.obstacles[static_cast<std::size_t>(t)];
    const LmdpController& active = in_secondary ? secondary : primary;
    evaluator.evaluate(step.position, obstacles, step.goal, fields);
    lmdp_log_policy(fields.repulsive.col(in_secondary ? 1 : 0), fields.attractive,
                    lmdp_weights(active.theta.alpha, active.beta), log_policy);
    const int heading = draw_heading(log_policy, generator);
    step.t = t;
    step.heading = heading;
    step.next_position = step.position + kStepLength * heading_vector(heading);
    step.controller = in_secondary ? ControllerRole::kSecondary : ControllerRole::kPrimary;
    sample.transitions.push_back(step);
    sample.obstacles.push_back(obstacles);
  }
  return sample;
}

SwitchingEvidence grid_evidence(const Trajectory& trajectory) {
  static const GridPrior prior = GridPrior::study_grid();
  const StepSimulator simulator(prior.support(), FieldEvaluation::kFast);
  SwitchingEvidence evidence;
  evidence.begin(trajectory, prior.support());
  StepEvidence step;
  for (int k = 0; k < trajectory.size(); ++k) {
    simulator.evaluate(trajectory, k, step);
    evidence.observe(step);
  }
  return evidence;
}

std::vector<bool> true_labels(const Trajectory& trajectory) {
  std::vector<bool> labels;
  for (const Transition& step : trajectory.transitions) {
    labels.push_back(step.controller == ControllerRole::kSecondary);
  }
  return labels;
}

}  // namespace abcirl::testing

#include <algorithm>

#include <abcirl/abc/simulator.h>
#include <abcirl/controllers/rl_controller.h>

namespace abcirl {
namespace {

std::vector<double> distinct_sigmas(const std::vector<FieldParameters>& support,
                                    std::vector<int>& column) {
  std::vector<double> sigmas;
  column.clear();
  for (const FieldParameters& cell : support) {
    const auto found = std::find(sigmas.begin(), sigmas.end(), cell.sigma);
    column.push_back(static_cast<int>(found - sigmas.begin()));
    if (found == sigmas.end()) sigmas.push_back(cell.sigma);
  }
  return sigmas;
}

}  // namespace

double predicted_distance(const Transition& step, int heading) {
  return (step.position + kStepLength * heading_vector(heading) - step.next_position).norm();
}

StepSimulator::StepSimulator(const std::vector<FieldParameters>& support, FieldEvaluation mode)
    : support_(&support), evaluator_(distinct_sigmas(support, sigma_column_), mode) {}

void StepSimulator::evaluate(const Trajectory& trajectory, int index,
                             StepEvidence& evidence) const {
  const Transition& step = trajectory.transitions[static_cast<std::size_t>(index)];
  const Points& obstacles = trajectory.obstacles[static_cast<std::size_t>(index)];
  evidence.index = index;
  evidence.transition = &step;
  evidence.obstacles = &obstacles;
  evidence.simulator = this;
  evidence.sigma_column = sigma_column_;
  evidence.field_terms = evaluator_.evaluate(step.position, obstacles, step.goal, evidence.fields);
  const std::vector<FieldParameters>& support = *support_;
  const std::size_t cells = support.size();
  evidence.headings.resize(cells);
  evidence.distances.resize(static_cast<Eigen::Index>(cells));
  for (std::size_t i = 0; i < cells; ++i) {
    const int heading = rl_heading(evidence.fields.repulsive.col(sigma_column_[i]),
                                   evidence.fields.attractive, support[i].alpha);
    evidence.headings[i] = heading;
    evidence.distances(static_cast<Eigen::Index>(i)) = predicted_distance(step, heading);
  }
}

std::vector<int> StepSimulator::simulate(const Transition& step, const Points& obstacles,
                                         std::span<const FieldParameters> particles) const {
  return simulate(step.position, step.goal, obstacles, particles);
}

std::vector<int> StepSimulator::simulate(const Vec2& position, const Vec2& goal,
                                         const Points& obstacles,
                                         std::span<const FieldParameters> particles) const {
  const std::vector<FieldParameters> list(particles.begin(), particles.end());
  std::vector<int> column;
  const BoundaryFieldEvaluator evaluator(distinct_sigmas(list, column), evaluator_.mode());
  BoundaryFields fields;
  evaluator.evaluate(position, obstacles, goal, fields);
  std::vector<int> headings(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    headings[i] = rl_heading(fields.repulsive.col(column[i]), fields.attractive, list[i].alpha);
  }
  return headings;
}

std::vector<int> StepEvidence::simulate(std::span<const FieldParameters> particles) const {
  return simulator->simulate(*transition, *obstacles, particles);
}

}  // namespace abcirl

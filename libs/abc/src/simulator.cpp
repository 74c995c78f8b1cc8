#include <algorithm>

#include <abcirl/abc/simulator.h>
#include <abcirl/controllers/rl_controller.h>
#include <abcirl/core/interrupt.h>

namespace abcirl {
namespace {

std::vector<double> distinct_sigmas(const std::vector<FieldParameters>& support,
                                    std::vector<int>& column) {
  std::vector<double> sigmas;
  column.clear();
  for (const FieldParameters& cell : support) {
    // The search is linear: a large population of distinct particles makes this loop long.
    throw_if_interrupted();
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

StepSimulator::StepSimulator(const std::vector<FieldParameters>& support,
                             FieldEvaluation field_evaluation, bool keep_cell_values)
    : support_(&support),
      keep_cell_values_(keep_cell_values),
      evaluator_(distinct_sigmas(support, sigma_column_), field_evaluation) {}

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
  if (keep_cell_values_) {
    evidence.cell_values.resize(kHeadingCount, static_cast<Eigen::Index>(cells));
  } else {
    evidence.cell_values.resize(0, 0);
  }
  for (std::size_t i = 0; i < cells; ++i) {
    const auto column = evidence.fields.repulsive.col(sigma_column_[i]);
    const int heading =
        keep_cell_values_
            ? rl_heading(column, evidence.fields.attractive, support[i].alpha,
                         evidence.cell_values.col(static_cast<Eigen::Index>(i)).data())
            : rl_heading(column, evidence.fields.attractive, support[i].alpha);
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
  // Particles in order of sigma, so that equal sigmas share a field column (found in
  // O(n log n), not by a linear search per particle), evaluated at most kSigmaChunk sigmas at
  // a time so that the 360 x sigmas field matrix stays small whatever the population. A
  // column does not depend on the other sigmas evaluated with it (BoundaryFieldEvaluator).
  constexpr std::size_t kSigmaChunk = 256;
  std::vector<std::size_t> order(particles.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return particles[a].sigma < particles[b].sigma;
  });
  std::vector<int> headings(particles.size());
  BoundaryFields fields;
  std::size_t begin = 0;
  while (begin < order.size()) {
    std::vector<double> sigmas;
    std::vector<int> column(order.size() - begin);
    std::size_t end = begin;
    for (; end < order.size(); ++end) {
      const double sigma = particles[order[end]].sigma;
      if (sigmas.empty() || sigma != sigmas.back()) {
        if (sigmas.size() == kSigmaChunk) break;
        sigmas.push_back(sigma);
      }
      column[end - begin] = static_cast<int>(sigmas.size()) - 1;
    }
    const BoundaryFieldEvaluator evaluator(std::move(sigmas), evaluator_.field_evaluation());
    evaluator.evaluate(position, obstacles, goal, fields);
    for (std::size_t k = begin; k < end; ++k) {
      headings[order[k]] = rl_heading(fields.repulsive.col(column[k - begin]), fields.attractive,
                                      particles[order[k]].alpha);
    }
    begin = end;
  }
  return headings;
}

std::vector<int> StepEvidence::simulate(std::span<const FieldParameters> particles) const {
  return simulator->simulate(*transition, *obstacles, particles);
}

}  // namespace abcirl

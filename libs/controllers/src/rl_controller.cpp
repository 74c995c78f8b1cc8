#include <abcirl/controllers/rl_controller.h>

#include <algorithm>
#include <array>

namespace abcirl {

int rl_heading(const Eigen::Ref<const Eigen::VectorXd>& repulsive,
               const Eigen::VectorXd& attractive, double alpha) {
  // Two passes: the minimum as a vectorised reduction, then the first heading that attains
  // it (ties go to the smallest h). A single running argmin serialises on its comparison and
  // was the larger part of an ABC step (docs/performance.md).
  std::array<double, kHeadingCount> values;
  const double beta = 1.0 - alpha;
  double lowest = alpha * repulsive(0) + beta * attractive(0);
  for (int k = 0; k < kHeadingCount; ++k) {
    values[k] = alpha * repulsive(k) + beta * attractive(k);
    lowest = std::min(lowest, values[k]);
  }
  int k = 0;
  while (values[k] != lowest) ++k;
  return k + 1;
}

RlController::RlController(FieldParameters parameters, FieldEvaluation mode)
    : parameters_(parameters), evaluator_({parameters.sigma}, mode) {}

Decision RlController::decide(const DecisionContext& context) {
  evaluator_.evaluate(context.position, context.obstacles, context.goal, fields_);
  return {rl_heading(fields_.repulsive.col(0), fields_.attractive, parameters_.alpha),
          ControllerRole::kPrimary};
}

}  // namespace abcirl

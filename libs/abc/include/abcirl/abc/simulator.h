#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include <abcirl/abc/prior.h>
#include <abcirl/controllers/boundary_fields.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

class StepSimulator;

/// What every scheme of a run learns from one observed step (docs/model.md 4, "Per step"): the
/// transition and obstacles, the fields at the 360 boundary states for the support's sigmas,
/// and for every support cell i the RL heading h*_i and distance d_i = |xhat'_i - x'_t|.
/// Computed once per step and shared by all methods, so adding a kernel costs no field work.
struct StepEvidence {
  int index = 0;  ///< position of the step in the trajectory
  const Transition* transition = nullptr;
  const Points* obstacles = nullptr;
  BoundaryFields fields;          ///< repulsive column per distinct support sigma
  std::vector<int> sigma_column;  ///< support cell -> column of fields.repulsive
  std::vector<int> headings;      ///< support cell -> RL heading h*_i
  Eigen::VectorXd distances;      ///< support cell -> d_i
  /// 360 x cells: alpha_i r(b_h) + (1 - alpha_i) g(b_h), the values the RL choice minimised
  /// (column i's minimum is row headings[i] - 1); empty unless the simulator keeps them.
  Eigen::MatrixXd cell_values;
  long long field_terms = 0;  ///< Gaussian terms evaluated (cost accounting)
  const StepSimulator* simulator = nullptr;

  /// RL headings of arbitrary parameters at this step (for schemes whose particles leave the
  /// support, such as sequential samplers). Evaluates their fields afresh.
  std::vector<int> simulate(std::span<const FieldParameters> particles) const;
};

/// The one-step RL simulator of ABC over a prior's support (docs/model.md 3 and 4). The field of
/// each distinct sigma is evaluated once and shared by every alpha of that sigma.
class StepSimulator {
 public:
  /// `support` must outlive the simulator (it is the prior's, which posteriors point into).
  /// `keep_cell_values`: fill StepEvidence::cell_values (140 x 360 doubles a step, written
  /// while the RL choices are made).
  StepSimulator(const std::vector<FieldParameters>& support, FieldEvaluation field_evaluation,
                bool keep_cell_values = false);

  /// Fills `evidence` for step `index` of `trajectory`.
  void evaluate(const Trajectory& trajectory, int index, StepEvidence& evidence) const;
  /// RL headings of `particles` for one decision.
  std::vector<int> simulate(const Transition& step, const Points& obstacles,
                            std::span<const FieldParameters> particles) const;
  /// The same from the decision's position and goal alone (what a forecast may know).
  std::vector<int> simulate(const Vec2& position, const Vec2& goal, const Points& obstacles,
                            std::span<const FieldParameters> particles) const;

  FieldEvaluation field_evaluation() const { return evaluator_.field_evaluation(); }
  const std::vector<FieldParameters>& support() const { return *support_; }

 private:
  const std::vector<FieldParameters>* support_;
  bool keep_cell_values_;
  std::vector<int> sigma_column_;
  BoundaryFieldEvaluator evaluator_;
};

/// Distance between the RL prediction for `heading` and the observed next position.
double predicted_distance(const Transition& step, int heading);

}  // namespace abcirl

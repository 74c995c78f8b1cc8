#pragma once

#include <abcirl/controllers/fields.h>
#include <abcirl/world/simulation.h>

namespace abcirl {

/// Heading of the APF controller (docs/model.md 3): d = -grad v_theta(x), rounded to the nearest
/// integer degree; straight for the goal when |d| = 0.
int apf_heading(const Vec2& position, const Points& obstacles, const Vec2& goal,
                const FieldParameters& parameters);

/// The ground-truth controller of the study (report section 2.2, Table 1).
class ApfController : public Policy {
 public:
  explicit ApfController(FieldParameters parameters, ControllerRole role = ControllerRole::kPrimary)
      : parameters_(parameters), role_(role) {}

  Decision decide(const DecisionContext& context) override;
  const FieldParameters& parameters() const { return parameters_; }

 private:
  FieldParameters parameters_;
  ControllerRole role_;
};

}  // namespace abcirl

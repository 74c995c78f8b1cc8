#pragma once

#include <abcirl/controllers/apf_controller.h>

namespace abcirl {

/// When the secondary controller takes over (docs/model.md 3, Experiments 2 and 3).
struct SwitchingOptions {
  double trigger_distance = 1.0;  ///< engage when min_j |x - o_j| < this and not engaged
  int engaged_steps = 10;         ///< decisions the secondary makes once engaged
};

/// A primary APF controller that hands over to a secondary APF controller near obstacles, as
/// a human briefly would (report section 2.4). Stateful: use one object per run.
class SwitchingController : public Policy {
 public:
  SwitchingController(FieldParameters primary, FieldParameters secondary,
                      SwitchingOptions options = {});
  Decision decide(const DecisionContext& context) override;

 private:
  ApfController primary_;
  ApfController secondary_;
  SwitchingOptions options_;
  int remaining_secondary_ = 0;  ///< secondary decisions still owed in the current takeover
};

}  // namespace abcirl

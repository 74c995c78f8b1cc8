#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <abcirl/evaluation/baselines.h>
#include <abcirl/likelihood/lmdp_likelihood.h>

namespace abcirl {

/// `oracle-plug-in` (docs/model.md 5, "Baselines"): the LMDP policy pi_{theta, beta}(b_h | x_t)
/// at the true parameters theta (the secondary's on its steps) with beta fitted along the rays
/// w = beta (alpha, 1 - alpha) on the steps before the last checkpoint (fit_beta_along_rays;
/// the uniform heading distribution before the first). It is what the methods' model can do
/// with the truth plugged in, not a ceiling: a fitted theta can score higher.
class OraclePlugInForecaster : public BaselineForecaster {
 public:
  OraclePlugInForecaster(FieldParameters primary, std::optional<FieldParameters> secondary,
                         FieldEvaluation field_evaluation, CheckpointSchedule schedule = {});
  std::string name() const override { return "oracle-plug-in"; }
  void begin_run(const Trajectory& trajectory) override;
  void forecast(const ForecastEvidence& evidence, ControllerRole acting,
                HeadingForecast& out) override;
  void observe(const StepEvidence& evidence) override;
  /// The beta of the current checkpoint (NaN before the first).
  double beta() const { return beta_; }

 private:
  const FieldParameters& theta_of(ControllerRole role) const;

  FieldParameters primary_;
  std::optional<FieldParameters> secondary_;
  FieldEvaluation field_evaluation_;
  CheckpointSchedule schedule_;
  const Trajectory* trajectory_ = nullptr;
  std::unique_ptr<LikelihoodData> data_;  ///< the run's steps before its last checkpoint
  BoundaryFieldEvaluator evaluator_;
  BoundaryFields fields_;
  int seen_ = 0;
  double beta_ = 0.0;
};

}  // namespace abcirl

#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <abcirl/abc/forecast.h>
#include <abcirl/abc/scheme.h>

namespace abcirl {

/// Grid ABC with the exponential kernel (docs/model.md 4) whose gamma is not fixed but fitted,
/// as the per-step likelihood posterior fits its beta: by maximum likelihood on the steps
/// before each checkpoint T_k = first * growth^k, never on the step it scores or later ones.
///
/// The kernel read as a likelihood of the observed next position x' on the circle of 360
/// boundary states is L_i(x') = exp(-gamma |xhat'_i - x'|) / Z(gamma), where Z(gamma) =
/// sum_h exp(-gamma |b_h - b_360|) is the same for every cell and step (the predicted position
/// is itself a boundary state, so its distances to the 360 candidates are always the same
/// set). Jointly over the grid cell and gamma, the log-likelihood of n steps is
/// -gamma D_i - n log Z(gamma) with D_i the sum of cell i's distances: the best cell is the one
/// of least D_i whatever gamma, and gamma maximises the concave -gamma D_min - n log Z(gamma)
/// on [gamma_min, gamma_max] (Brent's method). At step t the posterior is the exponential
/// kernel's at the gamma of the last checkpoint T_k <= t, the uniform prior before the first.
/// Its forecast of step t (docs/model.md 5) is the posterior after step t - 1 through the kernel
/// exp(-gamma d) / Z(gamma) at step t's gamma (the uniform heading distribution before the first
/// checkpoint, where gamma is 0).
class FittedExponentialScheme : public Scheme {
 public:
  /// `first` >= 1 and `growth` >= 2 (std::invalid_argument otherwise).
  FittedExponentialScheme(int first, int growth);
  void begin_run(const RunContext& context) override;
  void step(const StepEvidence& evidence, StepPosterior& posterior) override;
  void forecast(const ForecastEvidence& evidence, HeadingForecast& out) const override;
  /// The fitted gamma of each checkpoint reached ("gamma_before_step_T").
  std::vector<std::pair<std::string, std::string>> run_facts() const override;

  /// The gamma maximising -gamma * mean_distance - log Z(gamma) on [gamma_min, gamma_max]
  /// (the per-step form of the criterion above); gamma_max when mean_distance is 0.
  static double fit_gamma(double mean_distance);
  static constexpr double kGammaMin = 0.01;
  static constexpr double kGammaMax = 1000.0;

 private:
  /// gamma of the step about to be seen (fitted when it is a checkpoint).
  double gamma_for_next_step() const;

  int first_;
  int growth_;
  const std::vector<FieldParameters>* support_ = nullptr;
  Eigen::VectorXd distance_sums_;  ///< D_i over the steps seen so far
  int seen_ = 0;
  int next_checkpoint_ = 0;
  double gamma_ = 0.0;  ///< 0 before the first checkpoint
  std::vector<std::pair<int, double>> fitted_;
  Eigen::VectorXd last_log_probability_;  ///< the posterior of the last step
  mutable KernelProfile profile_;
  mutable double last_gamma_ = 0.0;  ///< gamma of profile_
  mutable bool profile_ready_ = false;
  mutable KernelMixtureForecaster forecaster_;
  mutable int pending_checkpoint_ = -1;  ///< checkpoint whose gamma pending_gamma_ holds
  mutable double pending_gamma_ = 0.0;
};

}  // namespace abcirl

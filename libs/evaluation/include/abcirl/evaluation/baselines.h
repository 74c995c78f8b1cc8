#pragma once

#include <optional>
#include <string>

#include <abcirl/abc/forecast.h>
#include <abcirl/abc/simulator.h>

namespace abcirl {

/// The checkpoints T_k = first * growth^k at which a forecast's temperature is refitted on the
/// steps before them (as the likelihood's beta and fitted-exponential's gamma are,
/// docs/model.md 4 and 6).
struct CheckpointSchedule {
  int first = 50;
  int growth = 4;
  /// True when `seen` steps (0 .. seen - 1) make a checkpoint.
  bool is_checkpoint(int seen) const;
};

/// A reference forecast that is not a method's (docs/model.md 5, "Baselines"): scored beside
/// the methods on the same steps. It forecasts step t from its pre-observation part and, where
/// it models the data-generating controller, from which controller acts at t (under the
/// switching rule of docs/model.md 3 a function of the steps before t); observe() then shows it
/// the whole step, so that it can fit a temperature on earlier steps.
class BaselineForecaster {
 public:
  virtual ~BaselineForecaster() = default;
  virtual std::string name() const = 0;
  virtual void begin_run(const Trajectory& trajectory) { (void)trajectory; }
  /// `out` may refer to the baseline's state until its next call.
  virtual void forecast(const ForecastEvidence& evidence, ControllerRole acting,
                        HeadingForecast& out) = 0;
  virtual void observe(const StepEvidence& evidence) { (void)evidence; }
};

/// `uniform-heading`: 1/360 for every heading (log score -log 360 = -5.886, CRPS 45 degrees).
class UniformHeadingForecaster : public BaselineForecaster {
 public:
  std::string name() const override { return "uniform-heading"; }
  void forecast(const ForecastEvidence&, ControllerRole, HeadingForecast& out) override {
    out.set_uniform();
  }
};

/// `prior-predictive`: the uniform grid prior through the study's kernel, the exponential with
/// gamma = 10 read as a distribution over the boundary states: what grid ABC forecasts before it
/// has seen a step, q_t(h) = (1/140) sum_i k_10(h | h*_ti).
class PriorPredictiveForecaster : public BaselineForecaster {
 public:
  static constexpr double kGamma = 10.0;
  PriorPredictiveForecaster();
  std::string name() const override { return "prior-predictive"; }
  void forecast(const ForecastEvidence& evidence, ControllerRole acting,
                HeadingForecast& out) override;

 private:
  KernelProfile profile_;
  KernelMixtureForecaster forecaster_;
  Eigen::VectorXd log_probability_;
};

/// `true-controller`: the controller that made the data, the APF controller at the true
/// parameters (the secondary's on its steps), with an exponential noise model around its
/// heading whose gamma is fitted on the steps before the last checkpoint (flat before the
/// first). The APF controller is deterministic, so on the study's runs its heading is the
/// observed one and gamma reaches its bound: an upper reference no method can pass.
class TrueControllerForecaster : public BaselineForecaster {
 public:
  TrueControllerForecaster(FieldParameters primary, std::optional<FieldParameters> secondary,
                           CheckpointSchedule schedule = {});
  std::string name() const override { return "true-controller"; }
  void begin_run(const Trajectory& trajectory) override;
  void forecast(const ForecastEvidence& evidence, ControllerRole acting,
                HeadingForecast& out) override;
  void observe(const StepEvidence& evidence) override;
  /// The APF heading of the last forecast step.
  int heading() const { return heading_; }

 private:
  FieldParameters primary_;
  std::optional<FieldParameters> secondary_;
  CheckpointSchedule schedule_;
  double distance_sum_ = 0.0;
  int seen_ = 0;
  double gamma_ = 0.0;
  int heading_ = 0;
  KernelProfile profile_;
  double profile_gamma_ = 0.0;
  KernelMixtureForecaster forecaster_;
};

/// The forecast of one heading h* through the exponential kernel: k_gamma(h | h*).
void exponential_kernel_forecast(int heading, double gamma, HeadingForecast& out);

}  // namespace abcirl

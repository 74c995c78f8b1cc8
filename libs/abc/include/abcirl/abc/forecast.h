#pragma once

#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include <abcirl/abc/kernel.h>
#include <abcirl/abc/simulator.h>

namespace abcirl {

// Forecasts of the next heading (docs/model.md 5, "Forecasts"): every method predicts the
// heading h_t of step t as a distribution over the 360 integer headings before it sees the
// step, from what is known before it (x_t, O_t, G_t, the fields at the boundary states and the
// cells' RL headings) and its posterior after step t - 1.

/// Largest angular offset between two integer headings, in degrees.
inline constexpr int kMaxHeadingOffset = 180;

/// What a forecast of step t may use: the step's evidence without its observation. It holds
/// neither x'_t, nor the observed heading h_t, nor the distances d_ti, so a forecast built from
/// it cannot look at the step it forecasts. Points into the StepEvidence it was made from.
struct ForecastEvidence {
  int index = 0;  ///< position of the step in the trajectory
  Vec2 position = Vec2::Zero();
  Vec2 goal = Vec2::Zero();
  const Points* obstacles = nullptr;
  const BoundaryFields* fields = nullptr;
  const std::vector<int>* sigma_column = nullptr;  ///< support cell -> column of fields
  const std::vector<int>* headings = nullptr;      ///< support cell -> RL heading h*_{t,i}
  /// The values the cells' RL choices minimised (StepEvidence::cell_values: 360 x cells, or
  /// empty when the simulator keeps none); like the headings, known before the observation.
  const Eigen::MatrixXd* cell_values = nullptr;
  const StepSimulator* simulator = nullptr;

  /// RL headings of arbitrary parameters at this step (fields evaluated afresh).
  std::vector<int> simulate(std::span<const FieldParameters> particles) const;
};

/// The pre-observation part of `evidence` (which must outlive the result).
ForecastEvidence forecast_evidence(const StepEvidence& evidence);

/// |b_h - b_h'| for two integer headings `offset` = |h - h'| degrees apart on the circle
/// (0..180): 2 * 0.13 * sin(offset / 2), the same for every position.
double boundary_offset_distance(int offset);

/// boundary_offset_distance() of the offsets 0..180, in order.
const Eigen::VectorXd& boundary_offset_distances();

/// Exact logs of a forecast's small probabilities, for forecasts held in linear form whose
/// smallest masses lose relative precision: log of the unnormalised mass at `heading`.
class ForecastTail {
 public:
  virtual ~ForecastTail() = default;
  virtual double log_mass(int heading) const = 0;
};

/// A distribution q over the 360 integer headings: a method's forecast of one step. Held as
/// normalised probabilities (a far tail may underflow to 0), with exact log probabilities on
/// demand: from stored logs, or from the log of the probability where it is accurate and from
/// a ForecastTail below that. A forecast that refers to a tail is valid while the tail is (for
/// a scheme's forecast: until the scheme's next forecast() or step()).
class HeadingForecast {
 public:
  /// The uniform distribution, 1/360 each.
  HeadingForecast();

  /// q(h), h = 1..360.
  double probability(int heading) const {
    return probability_[static_cast<std::size_t>(heading - 1)];
  }
  /// q(1) .. q(360), element k is heading k + 1; sums to 1.
  const std::array<double, kHeadingCount>& probabilities() const { return probability_; }
  /// log q(h) in nats, exact also where q(h) underflows in linear form.
  double log_probability(int heading) const;
  /// The most probable heading; ties go to the smallest.
  int mode() const;
  /// What set the forecast's sharpness, when its maker says (none after every set_ call).
  const ForecastTemperature& temperature() const { return temperature_; }
  void set_temperature(ForecastTemperature temperature) { temperature_ = temperature; }

  void set_uniform();
  /// From unnormalised log masses (finite for at least one heading), normalised in log space.
  void set_log_masses(const std::array<double, kHeadingCount>& log_masses);
  /// From unnormalised linear masses (non-negative, positive sum), normalised here. A mass
  /// below `exact_below` times the total is taken from `tail` for its log (tail may be null
  /// only when no mass is that small, or exact_below is 0).
  void set_masses(const std::array<double, kHeadingCount>& masses, const ForecastTail* tail,
                  double exact_below);

 private:
  std::array<double, kHeadingCount> probability_{};
  std::array<double, kHeadingCount> log_probability_{};  ///< valid when has_logs_
  bool has_logs_ = false;
  const ForecastTail* tail_ = nullptr;
  double exact_below_ = 0.0;  ///< probabilities below this take the tail's log
  double log_total_ = 0.0;    ///< log of the masses' sum (the tail's masses are unnormalised)
  ForecastTemperature temperature_;
};

/// A kernel read as a distribution over the 360 boundary states around a predicted one
/// (docs/model.md 5): k(h | h*) = w(|b_h - b_h*|) / Z, a fixed profile over the angular offset
/// |h - h*| for a given kernel and scale.
class KernelProfile {
 public:
  /// The flat profile (1/360): a kernel without information.
  KernelProfile();
  /// The profile of `kernel` at `scale` (Kernel::log_weights_at_scale of the 181 offset
  /// distances).
  static KernelProfile of(const Kernel& kernel, double scale);
  /// exp(-gamma d) / Z(gamma), gamma >= 0 (gamma = 0: flat).
  static KernelProfile exponential(double gamma);
  /// From the log weights of the offsets 0..180 (181 values, finite at offset 0).
  explicit KernelProfile(const Eigen::VectorXd& offset_log_weights);

  /// log k at angular offset 0..180 (normalised over the 360 states).
  double log_probability(int offset) const {
    return log_probability_[static_cast<std::size_t>(offset)];
  }
  /// k at circular offsets 0..719 ((h - h*) mod 360, repeated twice), for contiguous loops.
  const std::array<double, 2 * kHeadingCount>& circular() const { return circular_; }

 private:
  std::array<double, kMaxHeadingOffset + 1> log_probability_{};
  std::array<double, 2 * kHeadingCount> circular_{};
};

/// The forecast of a posterior over particles through a kernel (docs/model.md 5): q(h) =
/// sum_i p_i k(h | h*_i), the particles' mass gathered by heading first, then spread by the
/// profile (a circular convolution, O(360) per distinct heading). Keeps what the exact logs of
/// the tail need, so it must outlive the forecasts it makes (until its next forecast()).
class KernelMixtureForecaster : public ForecastTail {
 public:
  /// `log_probability`: normalised log probabilities of the particles; `headings`: their RL
  /// headings at the forecast step. `profile` must outlive the forecast.
  void forecast(const Eigen::VectorXd& log_probability, std::span<const int> headings,
                const KernelProfile& profile, HeadingForecast& out);
  double log_mass(int heading) const override;

 private:
  std::vector<double> log_probability_;
  std::vector<double> weights_;  ///< exp of log_probability_ (scratch)
  std::vector<int> headings_;
  const KernelProfile* profile_ = nullptr;
};

/// A profile per scale, recomputed only when the scale changes (a Gaussian kernel's scale moves
/// every step, an exponential kernel's never does).
class KernelProfileCache {
 public:
  const KernelProfile& profile(const Kernel& kernel, double scale);

 private:
  bool filled_ = false;
  double scale_ = 0.0;
  KernelProfile profile_;
};

/// What the kernel schemes share for their forecasts (docs/model.md 5): the posterior after the
/// last step, the kernel's scale on that step (Kernel::step_scale), and the forecast machinery.
/// Step t's forecast is q_t(h) = sum_i p_{t-1,i} k(h | h*_{t,i}), the kernel read as a
/// distribution over the boundary states at the previous step's scale; at the first step, the
/// prior through the kernel at scale 0 (a Gaussian kernel is then flat).
class KernelForecastState {
 public:
  /// Before the first step: the uniform prior over `cells` particles.
  void reset(std::size_t cells);
  /// Records step t's posterior and the kernel's scale on its distances.
  void record(const Eigen::VectorXd& log_probability, double scale);
  /// The forecast of particles whose RL headings at the forecast step are `headings` (the
  /// support cells' for a grid scheme), one per recorded log probability.
  void forecast(const Kernel& kernel, std::span<const int> headings, HeadingForecast& out) const;
  double scale() const { return scale_; }

 private:
  Eigen::VectorXd log_probability_;
  double scale_ = 0.0;
  mutable KernelProfileCache profiles_;
  mutable KernelMixtureForecaster forecaster_;
};

}  // namespace abcirl

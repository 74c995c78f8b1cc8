#include <cmath>

#include <abcirl/abc/fitted_exponential_scheme.h>
#include <abcirl/abc/forecast_scores.h>
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/evaluation/baselines.h>

namespace abcirl {

bool CheckpointSchedule::is_checkpoint(int seen) const {
  for (long long checkpoint = first; checkpoint <= seen; checkpoint *= growth) {
    if (checkpoint == seen) return true;
  }
  return false;
}

PriorPredictiveForecaster::PriorPredictiveForecaster()
    : profile_(KernelProfile::exponential(kGamma)) {}

void PriorPredictiveForecaster::forecast(const ForecastEvidence& evidence, ControllerRole,
                                         HeadingForecast& out) {
  const auto cells = static_cast<Eigen::Index>(evidence.headings->size());
  if (log_probability_.size() != cells) {
    log_probability_ = Eigen::VectorXd::Constant(cells, -std::log(static_cast<double>(cells)));
  }
  forecaster_.forecast(log_probability_, *evidence.headings, profile_, out);
  out.set_temperature({"gamma", kGamma});
}

TrueControllerForecaster::TrueControllerForecaster(FieldParameters primary,
                                                   std::optional<FieldParameters> secondary,
                                                   CheckpointSchedule schedule)
    : primary_(primary), secondary_(secondary), schedule_(schedule) {}

void TrueControllerForecaster::begin_run(const Trajectory&) {
  distance_sum_ = 0.0;
  seen_ = 0;
  gamma_ = 0.0;
  heading_ = 0;
}

void TrueControllerForecaster::forecast(const ForecastEvidence& evidence, ControllerRole acting,
                                        HeadingForecast& out) {
  const FieldParameters& theta =
      acting == ControllerRole::kSecondary && secondary_ ? *secondary_ : primary_;
  heading_ = apf_heading(evidence.position, *evidence.obstacles, evidence.goal, theta);
  if (gamma_ != profile_gamma_) {
    profile_ = KernelProfile::exponential(gamma_);
    profile_gamma_ = gamma_;
  }
  const Eigen::VectorXd certain = Eigen::VectorXd::Zero(1);
  const int headings[1] = {heading_};
  forecaster_.forecast(certain, headings, profile_, out);
  if (gamma_ > 0.0) out.set_temperature({"gamma", gamma_});
}

void TrueControllerForecaster::observe(const StepEvidence& evidence) {
  distance_sum_ +=
      boundary_offset_distance(angular_distance(heading_, evidence.transition->heading));
  ++seen_;
  if (schedule_.is_checkpoint(seen_)) {
    gamma_ = FittedExponentialScheme::fit_gamma(distance_sum_ / seen_);
  }
}

void exponential_kernel_forecast(int heading, double gamma, HeadingForecast& out) {
  std::array<double, kHeadingCount> log_masses{};
  const Eigen::VectorXd& distances = boundary_offset_distances();
  for (int h = 1; h <= kHeadingCount; ++h) {
    log_masses[static_cast<std::size_t>(h - 1)] = -gamma * distances(angular_distance(h, heading));
  }
  out.set_log_masses(log_masses);
  if (gamma > 0.0) out.set_temperature({"gamma", gamma});
}

}  // namespace abcirl

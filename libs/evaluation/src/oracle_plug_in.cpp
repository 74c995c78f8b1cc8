#include <cmath>
#include <limits>

#include <abcirl/evaluation/oracle_plug_in.h>

namespace abcirl {
namespace {

std::vector<double> sigmas_of(const FieldParameters& primary,
                              const std::optional<FieldParameters>& secondary) {
  std::vector<double> sigmas = {primary.sigma};
  if (secondary && secondary->sigma != primary.sigma) sigmas.push_back(secondary->sigma);
  return sigmas;
}

}  // namespace

OraclePlugInForecaster::OraclePlugInForecaster(FieldParameters primary,
                                               std::optional<FieldParameters> secondary,
                                               FieldEvaluation field_evaluation,
                                               CheckpointSchedule schedule)
    : primary_(primary),
      secondary_(secondary),
      field_evaluation_(field_evaluation),
      schedule_(schedule),
      evaluator_(sigmas_of(primary, secondary), field_evaluation) {}

const FieldParameters& OraclePlugInForecaster::theta_of(ControllerRole role) const {
  return role == ControllerRole::kSecondary && secondary_ ? *secondary_ : primary_;
}

void OraclePlugInForecaster::begin_run(const Trajectory& trajectory) {
  trajectory_ = &trajectory;
  seen_ = 0;
  beta_ = std::numeric_limits<double>::quiet_NaN();
  // The steps a checkpoint fit can use: those before the last checkpoint of the run.
  int last = 0;
  for (int seen = 1; seen < trajectory_->size(); ++seen) {
    if (schedule_.is_checkpoint(seen)) last = seen;
  }
  data_.reset();
  if (last == 0) return;
  std::vector<int> steps(static_cast<std::size_t>(last));
  for (int k = 0; k < last; ++k) steps[static_cast<std::size_t>(k)] = k;
  data_ = std::make_unique<LikelihoodData>(*trajectory_, steps, field_evaluation_);
  // Each step's fields at the sigma of the controller that made it.
  for (const ControllerRole role : {ControllerRole::kPrimary, ControllerRole::kSecondary}) {
    std::vector<int> columns;
    for (int k = 0; k < last; ++k) {
      if (trajectory_->transitions[static_cast<std::size_t>(k)].controller == role) {
        columns.push_back(k);
      }
    }
    if (!columns.empty()) data_->set_sigma(theta_of(role).sigma, columns);
  }
}

void OraclePlugInForecaster::forecast(const ForecastEvidence& evidence, ControllerRole acting,
                                      HeadingForecast& out) {
  if (std::isnan(beta_)) {
    out.set_uniform();
    return;
  }
  const FieldParameters& theta = theta_of(acting);
  evaluator_.evaluate(evidence.position, *evidence.obstacles, evidence.goal, fields_);
  const int column = theta.sigma == primary_.sigma ? 0 : 1;
  Eigen::VectorXd log_policy;
  lmdp_log_policy(fields_.repulsive.col(column), fields_.attractive,
                  lmdp_weights(theta.alpha, beta_), log_policy);
  std::array<double, kHeadingCount> log_masses{};
  for (int b = 0; b < kHeadingCount; ++b) log_masses[static_cast<std::size_t>(b)] = log_policy(b);
  out.set_log_masses(log_masses);
  out.set_temperature({"beta", beta_});
}

void OraclePlugInForecaster::observe(const StepEvidence&) {
  ++seen_;
  if (!data_ || !schedule_.is_checkpoint(seen_) || seen_ > data_->size()) return;
  std::vector<RayColumns> rays;
  for (const ControllerRole role : {ControllerRole::kPrimary, ControllerRole::kSecondary}) {
    RayColumns ray{theta_of(role).alpha, {}};
    for (int k = 0; k < seen_; ++k) {
      if (trajectory_->transitions[static_cast<std::size_t>(k)].controller == role) {
        ray.columns.push_back(k);
      }
    }
    rays.push_back(std::move(ray));
  }
  beta_ = fit_beta_along_rays(*data_, rays);
}

}  // namespace abcirl

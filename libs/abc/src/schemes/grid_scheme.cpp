#include <stdexcept>

#include <abcirl/abc/grid_scheme.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {

GridScheme::GridScheme(std::unique_ptr<Kernel> kernel) : kernel_(std::move(kernel)) {}

void GridScheme::begin_run(const RunContext& context) {
  support_ = &context.prior.support();
  if (support_->empty()) throw std::invalid_argument("grid ABC needs a discrete prior");
  forecasts_.reset(support_->size());
}

void GridScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
  posterior.particles = support_;
  posterior.on_support = true;
  const double scale = kernel_->step_scale(evidence.distances);
  kernel_->log_weights_at_scale(evidence.distances, scale, posterior.log_probability);
  normalise_log_weights(posterior.log_probability);  // uniform prior: posterior = weights
  posterior.headings = evidence.headings;
  forecasts_.record(posterior.log_probability, scale);
}

void GridScheme::forecast(const ForecastEvidence& evidence, HeadingForecast& out) const {
  forecasts_.forecast(*kernel_, *evidence.headings, out);
}

}  // namespace abcirl

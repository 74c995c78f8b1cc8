#include <stdexcept>

#include <abcirl/abc/windowed_scheme.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {

WindowedScheme::WindowedScheme(std::unique_ptr<Kernel> kernel, int window)
    : kernel_(std::move(kernel)), window_(window) {
  if (window_ < 1) throw std::invalid_argument("windowed ABC: window must be >= 1");
}

void WindowedScheme::begin_run(const RunContext& context) {
  support_ = &context.prior.support();
  if (support_->empty()) throw std::invalid_argument("windowed ABC needs a discrete prior");
  recent_.clear();
  sum_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(support_->size()));
  forecasts_.reset(support_->size());
}

void WindowedScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
  Eigen::VectorXd log_weights;
  const double scale = kernel_->step_scale(evidence.distances);
  kernel_->log_weights_at_scale(evidence.distances, scale, log_weights);
  // Each step's weights are normalised before they are combined, so the Gaussian kernels'
  // per-step scale s does not let one step dominate the window by its units.
  normalise_log_weights(log_weights);
  sum_ += log_weights;
  recent_.push_back(std::move(log_weights));
  if (static_cast<int>(recent_.size()) > window_) {
    sum_ -= recent_.front();
    recent_.pop_front();
  }
  if (window_ == 1) {
    posterior.log_probability = recent_.back();  // exactly the per-step scheme
  } else {
    posterior.log_probability = sum_;
    normalise_log_weights(posterior.log_probability);
  }
  posterior.particles = support_;
  posterior.on_support = true;
  posterior.headings = evidence.headings;
  forecasts_.record(posterior.log_probability, scale);
}

void WindowedScheme::forecast(const ForecastEvidence& evidence, HeadingForecast& out) const {
  forecasts_.forecast(*kernel_, *evidence.headings, out);
}

}  // namespace abcirl

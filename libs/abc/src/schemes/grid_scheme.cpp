#include <stdexcept>

#include <abcirl/abc/grid_schemes.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {

GridAbcScheme::GridAbcScheme(std::unique_ptr<Kernel> kernel) : kernel_(std::move(kernel)) {}

void GridAbcScheme::begin_run(const RunContext& context) {
  support_ = &context.prior.support();
  if (support_->empty()) throw std::invalid_argument("grid ABC needs a discrete prior");
}

void GridAbcScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
  posterior.particles = support_;
  posterior.on_support = true;
  kernel_->log_weights(evidence.distances, posterior.log_probability);
  normalise_log_weights(posterior.log_probability);  // uniform prior: posterior = weights
  posterior.headings = evidence.headings;
}

}  // namespace abcirl

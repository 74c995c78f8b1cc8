#pragma once

#include <deque>
#include <memory>

#include <abcirl/abc/kernel.h>
#include <abcirl/abc/scheme.h>

namespace abcirl {

/// Windowed grid ABC: the posterior at step t combines the kernel log weights of steps
/// t - W + 1 .. t (fewer at the start), treating them as independent evidence about one fixed
/// theta. W = 1 is GridScheme exactly. A remedy the report's conclusion asks for ("no
/// information between time steps is used") that still follows a controller switch within W.
class WindowedScheme : public Scheme {
 public:
  WindowedScheme(std::unique_ptr<Kernel> kernel, int window);
  void begin_run(const RunContext& context) override;
  void step(const StepEvidence& evidence, StepPosterior& posterior) override;
  void forecast(const ForecastEvidence& evidence, HeadingForecast& out) const override;

 private:
  std::unique_ptr<Kernel> kernel_;
  int window_;
  const std::vector<FieldParameters>* support_ = nullptr;
  std::deque<Eigen::VectorXd> recent_;  ///< normalised per-step log weights, newest last
  Eigen::VectorXd sum_;                 ///< sum of recent_
  KernelForecastState forecasts_;
};

}  // namespace abcirl

#pragma once

#include <memory>

#include <abcirl/abc/kernel.h>
#include <abcirl/abc/scheme.h>

namespace abcirl {

/// The study's method (report section 2.3; docs/model.md 4): at each step, the kernel weight of
/// every support cell's distance, normalised. Uses no information from other steps.
class GridScheme : public Scheme {
 public:
  explicit GridScheme(std::unique_ptr<Kernel> kernel);
  void begin_run(const RunContext& context) override;
  void step(const StepEvidence& evidence, StepPosterior& posterior) override;
  void forecast(const ForecastEvidence& evidence, HeadingForecast& out) const override;

 private:
  std::unique_ptr<Kernel> kernel_;
  const std::vector<FieldParameters>* support_ = nullptr;
  KernelForecastState forecasts_;
};

}  // namespace abcirl

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cxxabi.h>
#include <string>
#include <typeinfo>

#include <abcirl/abc/inference.h>
#include <abcirl/core/interrupt.h>

namespace abcirl {
namespace {

constexpr int kNormalisationCheckInterval = 64;  // steps between two normalisation checks

// The scheme's class, e.g. "abcirl::GridScheme": a scheme has no label of its own
// (MethodSpec), and a contract fault is the class's bug.
std::string scheme_name(const Scheme& scheme) {
  const char* mangled = typeid(scheme).name();
  int status = 0;
  char* demangled = abi::__cxa_demangle(mangled, nullptr, nullptr, &status);
  std::string name = status == 0 && demangled ? demangled : mangled;
  std::free(demangled);
  return name;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int argmax(const Eigen::VectorXd& values) {
  int best = 0;
  for (Eigen::Index i = 1; i < values.size(); ++i) {
    if (values(i) > values(best)) best = static_cast<int>(i);
  }
  return best;
}

void check_step_posterior(const Scheme& scheme, const StepPosterior& posterior, const Prior& prior,
                          int step) {
  const auto fail = [&](const std::string& what) {
    throw SchemeContractError("scheme " + scheme_name(scheme) + " at step " + std::to_string(step) +
                              ": " + what +
                              " (Scheme::step, libs/abc/include/abcirl/abc/scheme.h)");
  };
  if (posterior.particles == nullptr || posterior.particles->empty()) {
    fail("left StepPosterior::particles unset or empty");
  }
  const auto particles = static_cast<Eigen::Index>(posterior.particles->size());
  if (posterior.on_support && posterior.particles->size() != prior.support().size()) {
    fail("claims on_support with " + std::to_string(particles) + " particles; the prior has " +
         std::to_string(prior.support().size()) + " cells");
  }
  if (posterior.log_probability.size() != particles) {
    fail(std::to_string(posterior.log_probability.size()) + " log probabilities for " +
         std::to_string(particles) + " particles");
  }
  if (static_cast<Eigen::Index>(posterior.headings.size()) != particles) {
    fail(std::to_string(posterior.headings.size()) + " headings for " + std::to_string(particles) +
         " particles");
  }
  // Normalised: the probabilities, each at most 1, sum to 1 (1e-9 leaves room for the rounding
  // of a log-sum-exp shift, and catches a missing normalisation). A scheme that does not
  // normalise fails at its first step, so later steps are sampled: the exponentials would
  // otherwise cost a few per cent of a run.
  if (step % kNormalisationCheckInterval != 0) return;
  const double top = posterior.log_probability.maxCoeff();
  if (std::isnan(posterior.log_probability.sum()) || !(top <= 1e-12)) {
    fail("a log probability that is NaN or above 0");
  }
  const double total = (posterior.log_probability.array() - top).exp().sum() * std::exp(top);
  if (!(std::abs(total - 1.0) <= 1e-9)) {
    fail("probabilities summing to " + std::to_string(total) + ", not 1");
  }
}

void check_forecast(const Scheme& scheme, const HeadingForecast& forecast, int step) {
  double total = 0.0;
  bool in_range = true;
  for (const double q : forecast.probabilities()) {
    total += q;
    in_range = in_range && q >= 0.0 && q <= 1.0;
  }
  if (!in_range || !(std::abs(total - 1.0) <= 1e-9)) {
    throw SchemeContractError("scheme " + scheme_name(scheme) + " at step " + std::to_string(step) +
                              ": a forecast whose probabilities sum to " + std::to_string(total) +
                              " or leave [0, 1] (Scheme::forecast, "
                              "libs/abc/include/abcirl/abc/scheme.h)");
  }
}

InferenceCost run_inference(const Trajectory& trajectory, const Prior& prior,
                            std::vector<std::unique_ptr<Scheme>>& schemes,
                            FieldEvaluation field_evaluation, PosteriorSink& sink,
                            const Prior* continuous_prior, EvidenceObserver* observer) {
  bool cell_values = false;
  for (const auto& scheme : schemes) cell_values |= scheme->uses_cell_values();
  const StepSimulator simulator(prior.support(), field_evaluation, cell_values);
  InferenceCost cost;
  cost.scheme_seconds.assign(schemes.size(), 0.0);
  cost.forecast_seconds.assign(schemes.size(), 0.0);
  const RunContext context{trajectory, prior, simulator, continuous_prior};
  for (std::size_t m = 0; m < schemes.size(); ++m) {
    const auto start = std::chrono::steady_clock::now();
    schemes[m]->begin_run(context);
    cost.scheme_seconds[m] += seconds_since(start);
  }
  // The MAP particle of each method's previous step, for the one-step-ahead predictor.
  std::vector<FieldParameters> previous_map(schemes.size());
  std::vector<int> previous_map_cell(schemes.size(), -1);
  StepEvidence evidence;
  // Each method its own posterior: a scheme that left a field unset would otherwise inherit
  // the previous method's.
  std::vector<StepPosterior> posteriors(schemes.size());
  HeadingForecast forecast;
  for (int k = 0; k < trajectory.size(); ++k) {
    throw_if_interrupted();
    const auto evidence_start = std::chrono::steady_clock::now();
    simulator.evaluate(trajectory, k, evidence);
    cost.evidence_seconds += seconds_since(evidence_start);
    cost.field_terms += evidence.field_terms;
    sink.begin_step(evidence);
    if (observer != nullptr) {
      const auto observer_start = std::chrono::steady_clock::now();
      observer->observe(evidence);
      cost.observer_seconds += seconds_since(observer_start);
    }
    const ForecastEvidence before_observation = forecast_evidence(evidence);
    for (std::size_t m = 0; m < schemes.size(); ++m) {
      const auto forecast_start = std::chrono::steady_clock::now();
      schemes[m]->forecast(before_observation, forecast);
      cost.forecast_seconds[m] += seconds_since(forecast_start);
      if (k % kNormalisationCheckInterval == 0) check_forecast(*schemes[m], forecast, k);
      sink.consume_forecast(m, before_observation, forecast);
      const auto start = std::chrono::steady_clock::now();
      StepPosterior& posterior = posteriors[m];
      // Cleared, not freed: a scheme must set them every step, and the check below sees it.
      posterior.particles = nullptr;
      posterior.headings.clear();
      schemes[m]->step(evidence, posterior);
      check_step_posterior(*schemes[m], posterior, prior, k);
      int one_step_ahead = 0;
      if (k > 0) {
        one_step_ahead = previous_map_cell[m] >= 0
                             ? evidence.headings[static_cast<std::size_t>(previous_map_cell[m])]
                             : evidence.simulate({&previous_map[m], 1}).front();
      }
      const int map = argmax(posterior.log_probability);
      previous_map[m] = (*posterior.particles)[static_cast<std::size_t>(map)];
      previous_map_cell[m] = posterior.on_support ? map : -1;
      cost.scheme_seconds[m] += seconds_since(start);
      sink.consume(m, evidence, posterior, one_step_ahead);
    }
  }
  for (std::size_t m = 0; m < schemes.size(); ++m) {
    const auto start = std::chrono::steady_clock::now();
    schemes[m]->end_run();
    cost.scheme_seconds[m] += seconds_since(start);
  }
  return cost;
}

}  // namespace abcirl

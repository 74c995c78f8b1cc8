#include <algorithm>
#include <cmath>
#include <memory>

#include <abcirl/evaluation/baselines.h>
#include <abcirl/evaluation/oracle_plug_in.h>
#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/numerics/log_sum_exp.h>
#include <abcirl/numerics/statistics.h>

namespace abcirl {
namespace {

Vec2 step_of(int heading) { return kStepLength * heading_vector(heading); }

int predicted_heading(const StepRecord& step, Predictor predictor) {
  switch (predictor) {
    case Predictor::kMap:
      return step.map_heading;
    case Predictor::kPredictiveMode:
      return step.predictive_mode_heading;
    case Predictor::kOneStepAhead:
      return step.one_step_ahead_heading;
  }
  return 0;
}

// Headings are 1..360 (0: none), which a 16-bit integer holds.
std::int16_t compact_heading(int heading) { return static_cast<std::int16_t>(heading); }

}  // namespace

std::string_view to_string(Predictor predictor) {
  switch (predictor) {
    case Predictor::kMap:
      return "map";
    case Predictor::kPredictiveMode:
      return "predictive-mode";
    case Predictor::kOneStepAhead:
      return "one-step-ahead";
  }
  return "?";
}

struct RunAnalysis::Baseline {
  std::unique_ptr<BaselineForecaster> forecaster;
  ForecastScorer scorer;
};

RunAnalysis::RunAnalysis(const Trajectory& trajectory, std::vector<std::string> methods,
                         AnalysisOptions options)
    : trajectory_(trajectory), options_(std::move(options)) {
  for (std::string& method : methods) {
    Accumulator accumulator{MethodResults{}, {}, {}, {}, true, ForecastScorer(method), {}};
    accumulator.results.method = std::move(method);
    if (options_.keep_steps) {
      accumulator.results.steps.reserve(static_cast<std::size_t>(trajectory.size()));
    }
    accumulator.summaries.reserve(static_cast<std::size_t>(trajectory.size()));
    accumulators_.push_back(std::move(accumulator));
  }
  std::vector<std::unique_ptr<BaselineForecaster>> baselines;
  baselines.push_back(std::make_unique<UniformHeadingForecaster>());
  baselines.push_back(std::make_unique<PriorPredictiveForecaster>());
  if (options_.true_primary) {
    baselines.push_back(std::make_unique<OraclePlugInForecaster>(
        *options_.true_primary, options_.true_secondary, options_.field_evaluation));
    baselines.push_back(std::make_unique<TrueControllerForecaster>(*options_.true_primary,
                                                                   options_.true_secondary));
  }
  for (std::unique_ptr<BaselineForecaster>& baseline : baselines) {
    baseline->begin_run(trajectory_);
    ForecastScorer scorer(baseline->name());
    baselines_.push_back({std::move(baseline), std::move(scorer)});
  }
}

RunAnalysis::~RunAnalysis() = default;

void RunAnalysis::begin_step(const StepEvidence& evidence) {
  // The baselines forecast the step before it is seen, as the methods do; the controller that
  // acts is the one the switching rule picks from the steps before (docs/model.md 3).
  const ForecastEvidence before_observation = forecast_evidence(evidence);
  HeadingForecast forecast;
  for (Baseline& baseline : baselines_) {
    baseline.forecaster->forecast(before_observation, evidence.transition->controller, forecast);
    baseline.scorer.add(forecast, *evidence.transition);
    baseline.forecaster->observe(evidence);
  }
}

void RunAnalysis::consume_forecast(std::size_t method, const ForecastEvidence& evidence,
                                   const HeadingForecast& forecast) {
  Accumulator& accumulator = accumulators_.at(method);
  accumulator.forecast = accumulator.scorer.add(
      forecast, trajectory_.transitions[static_cast<std::size_t>(evidence.index)]);
}

void RunAnalysis::consume(std::size_t method, const StepEvidence& evidence,
                          const StepPosterior& posterior, int one_step_ahead_heading) {
  Accumulator& accumulator = accumulators_.at(method);
  const Transition& transition = *evidence.transition;
  const Eigen::VectorXd probability = posterior.log_probability.array().exp();

  StepRecord step;
  step.t = transition.t;
  step.controller = transition.controller;
  step.observed_heading = transition.heading;
  step.map_particle = argmax(posterior.log_probability);
  step.map = (*posterior.particles)[static_cast<std::size_t>(step.map_particle)];
  step.map_heading = posterior.headings[static_cast<std::size_t>(step.map_particle)];
  step.predictive_mode_heading = predictive_mode(probability, posterior.headings);
  step.one_step_ahead_heading = one_step_ahead_heading;
  step.entropy = entropy_bits(posterior.log_probability);
  const EpsilonDistribution epsilon =
      epsilon_distribution(probability, posterior.headings, transition.heading);
  step.p_eps0 = epsilon[0];
  step.p_eps_le2 = epsilon[0] + epsilon[1] + epsilon[2];
  step.forecast = accumulator.forecast;
  for (int e = 0; e < kEpsilonBins; ++e) {
    step.mean_eps += e * epsilon[static_cast<std::size_t>(e)];
    if (e > 90) step.p_eps_gt90 += epsilon[static_cast<std::size_t>(e)];
  }

  for (const Subset subset : kSubsets) {
    if (!contains(subset, transition.controller)) continue;
    const auto s = static_cast<std::size_t>(subset);
    for (int e = 0; e < kEpsilonBins; ++e) {
      accumulator.epsilon_sum[s][static_cast<std::size_t>(e)] +=
          epsilon[static_cast<std::size_t>(e)];
    }
    if (posterior.on_support) {
      Eigen::VectorXd& sum = accumulator.log_posterior_sum[s];
      if (sum.size() == 0) sum = Eigen::VectorXd::Zero(posterior.log_probability.size());
      sum += posterior.log_probability;
    }
  }
  accumulator.all_on_support = accumulator.all_on_support && posterior.on_support;
  if (options_.snapshot_steps.count(transition.t)) {
    accumulator.results.snapshots.emplace_back(transition.t, probability);
  }
  if (options_.keep_posteriors) accumulator.results.posteriors.push_back(probability);
  accumulator.results.particles = posterior.particles;
  StepSummary summary;
  summary.entropy = step.entropy;
  summary.controller = step.controller;
  for (const Predictor predictor : kPredictors) {
    summary.headings[static_cast<std::size_t>(predictor)] =
        compact_heading(predicted_heading(step, predictor));
  }
  accumulator.summaries.push_back(summary);
  if (options_.step_sink != nullptr) options_.step_sink->step(method, step, probability);
  if (options_.keep_steps) accumulator.results.steps.push_back(step);
}

std::vector<MethodResults> RunAnalysis::finish() {
  baseline_scores_.clear();
  for (const Baseline& baseline : baselines_) baseline_scores_.push_back(baseline.scorer.finish());
  std::vector<MethodResults> all;
  for (Accumulator& accumulator : accumulators_) {
    MethodResults& results = accumulator.results;
    results.forecasts = accumulator.scorer.finish();
    const double max_entropy =
        results.particles ? std::log2(static_cast<double>(results.particles->size())) : 0.0;
    for (const Subset subset : kSubsets) {
      SubsetMetrics& metrics = results.subsets[static_cast<std::size_t>(subset)];
      const std::vector<StepSummary>& steps = accumulator.summaries;
      std::vector<double> entropies;
      for (const StepSummary& step : steps) {
        if (contains(subset, step.controller)) entropies.push_back(step.entropy);
      }
      metrics.n_steps = static_cast<int>(entropies.size());
      for (const Predictor predictor : kPredictors) {
        std::vector<Vec2> observed_steps;
        std::vector<Vec2> predicted_steps;
        std::vector<Vec2> observed_positions;
        std::vector<Vec2> predicted_positions;
        for (std::size_t k = 0; k < steps.size(); ++k) {
          const int heading = steps[k].headings[static_cast<std::size_t>(predictor)];
          if (!contains(subset, steps[k].controller) || heading == 0) continue;
          const Transition& transition = trajectory_.transitions[k];
          observed_steps.push_back(transition.next_position - transition.position);
          predicted_steps.push_back(step_of(heading));
          observed_positions.push_back(transition.next_position);
          predicted_positions.push_back(transition.position + step_of(heading));
        }
        const auto p = static_cast<std::size_t>(predictor);
        metrics.predictor_steps[p] = static_cast<int>(observed_steps.size());
        metrics.r2[p] = r_squared(observed_steps, predicted_steps);
        metrics.r2_positions[p] = r_squared(observed_positions, predicted_positions);
      }
      if (metrics.n_steps == 0) continue;
      const auto s = static_cast<std::size_t>(subset);
      for (int e = 0; e < kEpsilonBins; ++e) {
        metrics.epsilon[static_cast<std::size_t>(e)] =
            accumulator.epsilon_sum[s][static_cast<std::size_t>(e)] / metrics.n_steps;
      }
      double sum = 0.0;
      int near_max = 0;
      for (const double h : entropies) {
        sum += h;
        if (max_entropy - h <= 0.01) ++near_max;
        const int bin = std::clamp(static_cast<int>(std::floor(h * 10.0)), 0, kEntropyBins - 1);
        ++metrics.entropy_histogram[static_cast<std::size_t>(bin)];
      }
      metrics.entropy_mean = sum / metrics.n_steps;
      metrics.entropy_median = median(entropies);
      metrics.near_max_share = static_cast<double>(near_max) / metrics.n_steps;
      if (accumulator.all_on_support && accumulator.log_posterior_sum[s].size() > 0) {
        const int cell = argmax(accumulator.log_posterior_sum[s]);
        metrics.pooled = PooledCell{cell, (*results.particles)[static_cast<std::size_t>(cell)]};
        metrics.pooled_log_posterior = accumulator.log_posterior_sum[s];
        normalise_log_weights(metrics.pooled_log_posterior);
      }
    }
    accumulator.summaries = {};  // a run's per-step data, freed as soon as it is summarised
    all.push_back(std::move(results));
  }
  return all;
}

}  // namespace abcirl

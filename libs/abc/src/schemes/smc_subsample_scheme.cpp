#include <cmath>
#include <stdexcept>

#include <abcirl/abc/simulator.h>
#include <abcirl/abc/smc_subsample_scheme.h>
#include <abcirl/core/format.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/core/random.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

// Particles between two polls of the interrupt flag in the per-particle loop: a poll is an
// atomic load, a particle a kernel over the support, so the polls cost nothing measurable and a
// stop request is seen within milliseconds.
constexpr std::size_t kInterruptInterval = 1024;

// Bisection steps for the next tempering exponent: 2^-50 of the remaining interval is far
// below anything the ESS can resolve.
constexpr int kBisectionSteps = 50;

double ess_of_increment(const Eigen::VectorXd& log_likelihood, double increment) {
  Eigen::VectorXd log_weights = increment * log_likelihood;
  normalise_log_weights(log_weights);
  return effective_sample_size(log_weights);
}

}  // namespace

SmcSubsampleScheme::SmcSubsampleScheme(std::unique_ptr<Kernel> kernel, SmcSubsampleOptions options)
    : kernel_(std::move(kernel)), options_(options) {
  if (options_.particles < 2 || options_.data_steps < 1 || options_.moves < 0 ||
      options_.shown < 1 || !(options_.ess_fraction > 0.0 && options_.ess_fraction < 1.0)) {
    throw std::invalid_argument("smc-subsample: bad options");
  }
}

Eigen::VectorXd SmcSubsampleScheme::log_likelihoods(const std::vector<FieldParameters>& thetas) {
  Eigen::VectorXd total = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(thetas.size()));
  Eigen::VectorXd distances;
  Eigen::VectorXd log_weights;
  for (std::size_t k = 0; k < data_steps_.size(); ++k) {
    throw_if_interrupted();
    const auto t = static_cast<std::size_t>(data_steps_[k]);
    const Transition& step = trajectory_->transitions[t];
    const std::vector<int> headings = simulator_->simulate(step, trajectory_->obstacles[t], thetas);
    const Eigen::VectorXd& reference = reference_distances_[k];
    const Eigen::Index last = reference.size();
    distances.resize(last + 1);
    distances.head(last) = reference;
    for (std::size_t i = 0; i < thetas.size(); ++i) {
      if (i % kInterruptInterval == 0) throw_if_interrupted();
      distances(last) = predicted_distance(step, headings[i]);
      kernel_->log_weights(distances, log_weights);
      total(static_cast<Eigen::Index>(i)) += log_weights(last);
    }
  }
  total *= data_scale_;
  simulations_ += static_cast<long long>(thetas.size() * data_steps_.size());
  return total;
}

void SmcSubsampleScheme::move(std::vector<FieldParameters>& thetas, Eigen::VectorXd& log_likelihood,
                              double lambda, const Prior& prior) {
  for (int sweep = 0; sweep < options_.moves; ++sweep) {
    const Eigen::Matrix2d factor = random_walk_factor(thetas);

    std::vector<FieldParameters> proposals;
    std::vector<std::size_t> proposed;  // particle of each proposal inside the prior
    for (std::size_t i = 0; i < thetas.size(); ++i) {
      const Eigen::Vector2d z(portable_normal(generator_), portable_normal(generator_));
      const Eigen::Vector2d step = factor * z;
      const FieldParameters candidate{thetas[i].sigma + step(0), thetas[i].alpha + step(1)};
      if (std::isfinite(prior.log_density(candidate))) {
        proposals.push_back(candidate);
        proposed.push_back(i);
      }
    }
    const Eigen::VectorXd candidate_log_likelihood = log_likelihoods(proposals);
    for (std::size_t j = 0; j < proposals.size(); ++j) {
      const std::size_t i = proposed[j];
      const auto row = static_cast<Eigen::Index>(i);
      const double log_ratio =
          lambda * (candidate_log_likelihood(static_cast<Eigen::Index>(j)) - log_likelihood(row)) +
          prior.log_density(proposals[j]) - prior.log_density(thetas[i]);
      ++proposals_;
      if (std::log(1.0 - portable_uniform(generator_)) < log_ratio) {
        thetas[i] = proposals[j];
        log_likelihood(row) = candidate_log_likelihood(static_cast<Eigen::Index>(j));
        ++accepted_;
      }
    }
    proposals_ += static_cast<long long>(thetas.size() - proposals.size());  // outside: rejected
  }
}

void SmcSubsampleScheme::begin_run(const RunContext& context) {
  generator_.seed(options_.seed);
  trajectory_ = &context.trajectory;
  simulator_ = &context.simulator;
  stages_ = 0;
  simulations_ = proposals_ = accepted_ = 0;
  std::optional<UniformPrior> hull;
  const Prior* prior = context.continuous_prior;
  if (!prior) {
    const auto* grid = dynamic_cast<const GridPrior*>(&context.prior);
    if (!grid)
      throw std::invalid_argument("smc-subsample needs a continuous prior or a grid prior");
    hull.emplace(grid->hull());
    prior = &*hull;
  }

  choose_data_steps(context);
  temper(*prior);
  pick_shown();
  forecasts_.reset(shown_.size());
  forecasts_.record(shown_log_probability_, 0.0);
  headings_step_ = -1;
}

void SmcSubsampleScheme::choose_data_steps(const RunContext& context) {
  const int n_steps = context.trajectory.size();
  const int d = std::min(options_.data_steps, n_steps);
  data_scale_ = d == 0 ? 1.0 : static_cast<double>(n_steps) / d;
  data_steps_.clear();
  reference_distances_.clear();
  const std::vector<FieldParameters>& support = context.prior.support();
  for (int k = 0; k < d; ++k) {
    // Midpoints of D equal parts of the run: evenly spaced, neither end favoured.
    const int t = static_cast<int>((2LL * k + 1) * n_steps / (2LL * d));
    data_steps_.push_back(t);
    const auto u = static_cast<std::size_t>(t);
    const Transition& step = context.trajectory.transitions[u];
    const std::vector<int> headings =
        support.empty()
            ? std::vector<int>{}
            : context.simulator.simulate(step, context.trajectory.obstacles[u], support);
    Eigen::VectorXd reference(static_cast<Eigen::Index>(headings.size()));
    for (std::size_t i = 0; i < headings.size(); ++i) {
      reference(static_cast<Eigen::Index>(i)) = predicted_distance(step, headings[i]);
    }
    reference_distances_.push_back(std::move(reference));
  }
}

void SmcSubsampleScheme::temper(const Prior& prior) {
  const int n = options_.particles;
  std::vector<FieldParameters> thetas = prior.sample(static_cast<std::size_t>(n), generator_);
  Eigen::VectorXd log_likelihood = log_likelihoods(thetas);
  Eigen::VectorXd log_weights = Eigen::VectorXd::Constant(n, -std::log(static_cast<double>(n)));
  const double target = options_.ess_fraction * n;
  double lambda = 0.0;
  while (lambda < 1.0) {
    double next = 1.0;
    if (stages_ + 1 < kMaxSmcSubsampleStages &&
        ess_of_increment(log_likelihood, 1.0 - lambda) < target) {
      double low = 0.0;  // increments of the exponent, the ESS falls as they grow
      double high = 1.0 - lambda;
      for (int b = 0; b < kBisectionSteps; ++b) {
        const double middle = 0.5 * (low + high);
        (ess_of_increment(log_likelihood, middle) >= target ? low : high) = middle;
      }
      next = lambda + low;
    }
    log_weights = (next - lambda) * log_likelihood;  // weights were equal before this stage
    normalise_log_weights(log_weights);
    lambda = next;
    ++stages_;
    if (lambda >= 1.0) break;
    const Eigen::VectorXd weights = log_weights.array().exp();
    const std::vector<int> offspring = systematic_resample(weights, n, generator_);
    std::vector<FieldParameters> resampled;
    Eigen::VectorXd resampled_log_likelihood(n);
    for (int i = 0; i < n; ++i) {
      resampled.push_back(thetas[static_cast<std::size_t>(offspring[static_cast<std::size_t>(i)])]);
      resampled_log_likelihood(i) = log_likelihood(offspring[static_cast<std::size_t>(i)]);
    }
    thetas = std::move(resampled);
    log_likelihood = std::move(resampled_log_likelihood);
    move(thetas, log_likelihood, lambda, prior);
  }
  population_.particles = thetas;
  population_.log_weights = log_weights;
  population_.effective_sample_size = effective_sample_size(log_weights);
}

void SmcSubsampleScheme::pick_shown() {
  // The per-step output: `shown` systematic draws, equal particles merged.
  const std::vector<int> picks =
      systematic_resample(population_.log_weights.array().exp(), options_.shown, generator_);
  shown_.clear();
  std::vector<int> counts;
  for (std::size_t k = 0; k < picks.size(); ++k) {
    if (k > 0 && picks[k] == picks[k - 1]) {
      ++counts.back();
    } else {
      shown_.push_back(population_.particles[static_cast<std::size_t>(picks[k])]);
      counts.push_back(1);
    }
  }
  shown_log_probability_.resize(static_cast<Eigen::Index>(counts.size()));
  for (std::size_t k = 0; k < counts.size(); ++k) {
    shown_log_probability_(static_cast<Eigen::Index>(k)) =
        std::log(static_cast<double>(counts[k]) / options_.shown);
  }
}

void SmcSubsampleScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
  posterior.particles = &shown_;
  posterior.on_support = false;
  posterior.log_probability = shown_log_probability_;
  // The forecast of this step has simulated the shown particles already.
  posterior.headings =
      headings_step_ == evidence.index ? shown_headings_ : evidence.simulate(shown_);
  forecasts_.record(shown_log_probability_, kernel_->step_scale(evidence.distances));
}

void SmcSubsampleScheme::forecast(const ForecastEvidence& evidence, HeadingForecast& out) const {
  shown_headings_ = evidence.simulate(shown_);
  headings_step_ = evidence.index;
  forecasts_.forecast(*kernel_, shown_headings_, out);
}

std::vector<std::pair<std::string, std::string>> SmcSubsampleScheme::run_facts() const {
  return {{"smc_stages", std::to_string(stages_)},
          {"smc_ess", format_double(population_.effective_sample_size)},
          {"smc_acceptance", format_double(acceptance_rate())},
          {"smc_simulations", std::to_string(simulations_)}};
}

}  // namespace abcirl

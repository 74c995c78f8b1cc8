#include <cassert>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

#include <abcirl/abc/smc_scheme.h>
#include <abcirl/core/format.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/core/random.h>
#include <abcirl/numerics/log_sum_exp.h>

namespace abcirl {
namespace {

// Particles between polls of the interrupt flag where each costs a pass over the steps so far
// (at most 2000 lookups, some 20 microseconds): a large population still stops within 1 s.
constexpr std::size_t kPollInterval = 64;

}  // namespace

SmcScheme::SmcScheme(std::unique_ptr<Kernel> kernel, SmcOptions options)
    : kernel_(std::move(kernel)), options_(options) {
  if (options_.particles < 2 || options_.particles > kMaxSmcParticles || options_.moves < 0 ||
      options_.shown < 1 || !(options_.ess_fraction > 0.0 && options_.ess_fraction < 1.0) ||
      !(options_.spacing > 0.0)) {
    throw std::invalid_argument("smc: bad options");
  }
}

void SmcScheme::begin_run(const RunContext& context) {
  generator_.seed(options_.seed);
  resamplings_ = 0;
  proposals_ = accepted_ = screened_ = 0;
  steps_seen_ = 0;
  if (context.continuous_prior) {
    const auto* uniform = dynamic_cast<const UniformPrior*>(context.continuous_prior);
    if (!uniform) throw std::invalid_argument("smc needs a uniform continuous prior");
    box_.emplace(*uniform);
  } else {
    const auto* grid = dynamic_cast<const GridPrior*>(&context.prior);
    if (!grid) throw std::invalid_argument("smc needs a continuous prior or a grid prior");
    box_.emplace(grid->hull());
  }
  lattice_.reset();
  lattice_.emplace(context.trajectory, *kernel_, *box_, context.simulator.field_evaluation());
  level_ = 0;
  const int n = options_.particles;
  thetas_ = box_->sample(static_cast<std::size_t>(n), generator_);
  points_.resize(thetas_.size());
  for (std::size_t i = 0; i < thetas_.size(); ++i)
    points_[i] = lattice_->point(thetas_[i].sigma, level_);
  log_likelihood_ = Eigen::VectorXd::Zero(n);
  log_weights_ = Eigen::VectorXd::Constant(n, -std::log(static_cast<double>(n)));
  // The first step's forecast: the whole prior population, equally weighted.
  shown_ = thetas_;
  shown_log_probability_ = log_weights_;
  forecasts_.reset(shown_.size());
  forecasts_.record(shown_log_probability_, 0.0);
}

void SmcScheme::step(const StepEvidence& evidence, StepPosterior& posterior) {
  throw_if_interrupted();
  const int t = evidence.index;
  assert(t == steps_seen_);
  lattice_->set_reference(t, evidence.distances);
  lattice_->extend(points_, t + 1);
  for (std::size_t i = 0; i < thetas_.size(); ++i) {
    const double w = lattice_->step_log_weight(points_[i], thetas_[i].alpha, t);
    log_likelihood_(static_cast<Eigen::Index>(i)) += w;
    log_weights_(static_cast<Eigen::Index>(i)) += w;
  }
  normalise_log_weights(log_weights_);
  steps_seen_ = t + 1;
  refine(steps_seen_);
  if (effective_sample_size(log_weights_) < options_.ess_fraction * options_.particles) {
    resample_move(steps_seen_);
  }
  draw_shown(t);
  forecasts_.reset(shown_.size());
  forecasts_.record(shown_log_probability_, kernel_->step_scale(evidence.distances));
  posterior.particles = &shown_;
  posterior.on_support = false;
  posterior.log_probability = shown_log_probability_;
  posterior.headings = shown_headings_;
}

void SmcScheme::forecast(const ForecastEvidence& evidence, HeadingForecast& out) const {
  forecasts_.forecast(*kernel_, evidence.simulate(shown_), out);
}

void SmcScheme::refine(int steps) {
  double mean = 0.0;
  double square = 0.0;
  for (std::size_t i = 0; i < thetas_.size(); ++i) {
    const double w = std::exp(log_weights_(static_cast<Eigen::Index>(i)));
    const double x = std::log(thetas_[i].sigma);
    mean += w * x;
    square += w * x * x;
  }
  const double sd = std::sqrt(std::max(0.0, square - mean * mean));
  int level = level_;
  while (level < kLatticeFinestLevel && lattice_->spacing(level) > options_.spacing * sd) ++level;
  if (level == level_) return;
  level_ = level;
  for (std::size_t i = 0; i < thetas_.size(); ++i)
    points_[i] = lattice_->point(thetas_[i].sigma, level_);
  lattice_->extend(points_, steps);
  for (std::size_t i = 0; i < thetas_.size(); ++i) {
    if (i % kPollInterval == 0) throw_if_interrupted();
    const auto row = static_cast<Eigen::Index>(i);
    const double refined = lattice_->log_likelihood(points_[i], thetas_[i].alpha, steps);
    log_weights_(row) += refined - log_likelihood_(row);
    log_likelihood_(row) = refined;
  }
  normalise_log_weights(log_weights_);
}

void SmcScheme::resample_move(int steps) {
  ++resamplings_;
  const int n = options_.particles;
  const std::vector<int> offspring = systematic_resample(log_weights_.array().exp(), n, generator_);
  std::vector<FieldParameters> thetas;
  std::vector<int> points;
  Eigen::VectorXd log_likelihood(n);
  thetas.reserve(static_cast<std::size_t>(n));
  points.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto parent = static_cast<std::size_t>(offspring[static_cast<std::size_t>(i)]);
    thetas.push_back(thetas_[parent]);
    points.push_back(points_[parent]);
    log_likelihood(i) = log_likelihood_(static_cast<Eigen::Index>(parent));
  }
  thetas_ = std::move(thetas);
  points_ = std::move(points);
  log_likelihood_ = std::move(log_likelihood);
  log_weights_.setConstant(-std::log(static_cast<double>(n)));
  move(steps);
}

void SmcScheme::move(int steps) {
  const UniformPrior& prior = *box_;
  std::vector<FieldParameters> proposals;
  std::vector<int> proposal_points;
  std::vector<double> screen_ratios;  // log surrogate ratio of each screened proposal
  std::vector<std::size_t> proposed;  // particle of each proposal that passed the screen
  for (int sweep = 0; sweep < options_.moves; ++sweep) {
    throw_if_interrupted();
    const PopulationMoments moments = population_moments(thetas_);
    const Eigen::Matrix2d factor = random_walk_factor(moments);
    // Delayed acceptance (Christen & Fox 2005): a proposal first passes a screen with the
    // population's normal as the surrogate target, and only then meets the likelihood, with
    // the surrogate's ratio divided out, so the chain still targets the posterior exactly. The
    // screen spares the likelihood lookups, and the fields of a new lattice point, of a
    // proposal far in the tails.
    Eigen::Matrix2d precision = moments.covariance;
    precision.diagonal().array() += 1e-10;
    precision = precision.inverse().eval();
    const auto surrogate = [&](const FieldParameters& theta) {
      const Eigen::Vector2d x = Eigen::Vector2d(theta.sigma, theta.alpha) - moments.mean;
      return -0.5 * x.dot(precision * x);
    };
    proposals.clear();
    proposal_points.clear();
    screen_ratios.clear();
    proposed.clear();
    for (std::size_t i = 0; i < thetas_.size(); ++i) {
      const Eigen::Vector2d z(portable_normal(generator_), portable_normal(generator_));
      const Eigen::Vector2d jump = factor * z;
      const FieldParameters candidate{thetas_[i].sigma + jump(0), thetas_[i].alpha + jump(1)};
      ++proposals_;
      if (!prior.contains(candidate)) continue;  // zero prior density: rejected
      const double screen = surrogate(candidate) - surrogate(thetas_[i]);
      if (!(std::log(1.0 - portable_uniform(generator_)) < screen)) continue;
      proposals.push_back(candidate);
      proposal_points.push_back(lattice_->point(candidate.sigma, level_));
      screen_ratios.push_back(screen);
      proposed.push_back(i);
    }
    screened_ += static_cast<long long>(proposals.size());
    lattice_->extend(proposal_points, steps);
    // The prior is uniform on its box, so the ratio is the likelihoods' alone.
    for (std::size_t j = 0; j < proposals.size(); ++j) {
      if (j % kPollInterval == 0) throw_if_interrupted();
      const std::size_t i = proposed[j];
      const double candidate =
          lattice_->log_likelihood(proposal_points[j], proposals[j].alpha, steps);
      // alpha_2 = min(1, (pi(y) / pi(x)) / (surrogate(y) / surrogate(x))) for a symmetric
      // proposal: the screen's acceptances alpha_1(y, x) / alpha_1(x, y) are the inverse of
      // its ratio whichever way it falls.
      const double log_ratio =
          candidate - log_likelihood_(static_cast<Eigen::Index>(i)) - screen_ratios[j];
      if (std::log(1.0 - portable_uniform(generator_)) < log_ratio) {
        thetas_[i] = proposals[j];
        points_[i] = proposal_points[j];
        log_likelihood_(static_cast<Eigen::Index>(i)) = candidate;
        ++accepted_;
      }
    }
  }
}

void SmcScheme::draw_shown(int step) {
  const std::vector<int> picks =
      systematic_resample(log_weights_.array().exp(), options_.shown, generator_);
  shown_.clear();
  shown_headings_.clear();
  std::vector<int> counts;
  for (std::size_t k = 0; k < picks.size(); ++k) {
    if (k > 0 && picks[k] == picks[k - 1]) {
      ++counts.back();
      continue;
    }
    const auto i = static_cast<std::size_t>(picks[k]);
    shown_.push_back({lattice_->sigma(points_[i]), thetas_[i].alpha});
    shown_headings_.push_back(lattice_->heading(points_[i], thetas_[i].alpha, step));
    counts.push_back(1);
  }
  shown_log_probability_.resize(static_cast<Eigen::Index>(counts.size()));
  for (std::size_t k = 0; k < counts.size(); ++k) {
    shown_log_probability_(static_cast<Eigen::Index>(k)) =
        std::log(static_cast<double>(counts[k]) / options_.shown);
  }
}

std::optional<RunPosterior> SmcScheme::run_posterior() const {
  return RunPosterior{thetas_, log_weights_, effective_sample_size(log_weights_)};
}

std::vector<std::pair<std::string, std::string>> SmcScheme::run_facts() const {
  long long points = 0;
  if (lattice_) {
    for (int p = 0; p < lattice_->points(); ++p) points += lattice_->steps_at(p) > 0 ? 1 : 0;
  }
  return {{"smc_resamplings", std::to_string(resamplings_)},
          {"smc_ess", format_double(effective_sample_size(log_weights_))},
          {"smc_acceptance", format_double(acceptance_rate())},
          {"smc_screened", std::to_string(screened_)},
          {"smc_field_columns", std::to_string(field_columns())},
          {"smc_lattice_points", std::to_string(points)},
          {"smc_lattice_level", std::to_string(level_)}};
}

}  // namespace abcirl

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>

#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/switching/switching_fit.h>
#include <abcirl/switching/weighted_lmdp.h>

namespace abcirl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The exponential kernel as an emission: p(b_h | theta) = exp(-gamma d_h) / Z(gamma), d_h the
// distance between the boundary state of the observed heading and that of the RL heading of
// theta. With integer headings d_h = |0.13 u(h) - 0.13 u(h*)| depends only on h - h*, so
// Z(gamma) = sum_h exp(-gamma |0.13 u(h) - 0.13 u(360)|) is the same for every cell and step.
double log_kernel_normaliser(double gamma) {
  double total = 0.0;
  for (int h = 1; h <= kHeadingCount; ++h) {
    const double d = kStepLength * (heading_vector(h) - heading_vector(kHeadingCount)).norm();
    total += std::exp(-gamma * d);
  }
  return std::log(total);
}

struct KernelChoice {
  int cell = 0;
  int gamma = 0;  // index into the gamma grid
};

// The kernel stage on the grid: emissions -gamma d_ti - log Z(gamma) for a (cell, gamma) pair
// per controller; M-step = argmax of responsibility-weighted column sums.
class KernelStage {
 public:
  KernelStage(const SwitchingEvidence& evidence, const SwitchingOptions& options)
      : distances_(evidence.distances()), options_(options) {
    for (const double gamma : options.kernel_gammas) {
      log_normaliser_.push_back(log_kernel_normaliser(gamma));
    }
    const std::vector<FieldParameters>& support = evidence.support();
    for (const FieldParameters& cell : support) {
      const auto found = std::find(sigmas_.begin(), sigmas_.end(), cell.sigma);
      cell_sigma_.push_back(static_cast<int>(found - sigmas_.begin()));
      if (found == sigmas_.end()) sigmas_.push_back(cell.sigma);
    }
  }

  // Best (cell, gamma) of one controller for each cell, given its step weights: the value
  // max_gamma sum_t w_t (-gamma d_ti - log Z(gamma)) and the gamma attaining it.
  void cell_values(const Eigen::VectorXd& weights, Eigen::VectorXd& value,
                   std::vector<int>& gamma) const {
    const Eigen::VectorXd sums = distances_.transpose() * weights;
    const double total = weights.sum();
    value.resize(sums.size());
    gamma.assign(static_cast<std::size_t>(sums.size()), 0);
    for (Eigen::Index i = 0; i < sums.size(); ++i) {
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t g = 0; g < log_normaliser_.size(); ++g) {
        const double v = -options_.kernel_gammas[g] * sums(i) - total * log_normaliser_[g];
        if (v > best) {
          best = v;
          gamma[static_cast<std::size_t>(i)] = static_cast<int>(g);
        }
      }
      value(i) = best;
    }
  }

  KernelChoice single(const Eigen::VectorXd& weights) const {
    Eigen::VectorXd value;
    std::vector<int> gamma;
    cell_values(weights, value, gamma);
    KernelChoice choice;
    value.maxCoeff(&choice.cell);
    choice.gamma = gamma[static_cast<std::size_t>(choice.cell)];
    return choice;
  }

  // M-step for both controllers; with tie_sigma the two cells share their sigma.
  std::pair<KernelChoice, KernelChoice> pair(const Eigen::VectorXd& secondary) const {
    const Eigen::VectorXd primary = Eigen::VectorXd::Ones(secondary.size()) - secondary;
    if (!options_.tie_sigma) return {single(primary), single(secondary)};
    Eigen::VectorXd value_primary, value_secondary;
    std::vector<int> gamma_primary, gamma_secondary;
    cell_values(primary, value_primary, gamma_primary);
    cell_values(secondary, value_secondary, gamma_secondary);
    const double none = -std::numeric_limits<double>::infinity();
    std::vector<int> best_primary(sigmas_.size(), -1), best_secondary(sigmas_.size(), -1);
    for (int i = 0; i < static_cast<int>(value_primary.size()); ++i) {
      const auto s = static_cast<std::size_t>(cell_sigma_[static_cast<std::size_t>(i)]);
      if (best_primary[s] < 0 || value_primary(i) > value_primary(best_primary[s])) {
        best_primary[s] = i;
      }
      if (best_secondary[s] < 0 || value_secondary(i) > value_secondary(best_secondary[s])) {
        best_secondary[s] = i;
      }
    }
    double best = none;
    std::size_t chosen = 0;
    for (std::size_t s = 0; s < sigmas_.size(); ++s) {
      const double v = value_primary(best_primary[s]) + value_secondary(best_secondary[s]);
      if (v > best) {
        best = v;
        chosen = s;
      }
    }
    const int p = best_primary[chosen];
    const int q = best_secondary[chosen];
    return {{p, gamma_primary[static_cast<std::size_t>(p)]},
            {q, gamma_secondary[static_cast<std::size_t>(q)]}};
  }

  void emissions(const KernelChoice& choice, Eigen::Ref<Eigen::VectorXd> out) const {
    const auto g = static_cast<std::size_t>(choice.gamma);
    out = -options_.kernel_gammas[g] * distances_.col(choice.cell).array() - log_normaliser_[g];
  }

  double gamma(const KernelChoice& choice) const {
    return options_.kernel_gammas[static_cast<std::size_t>(choice.gamma)];
  }

 private:
  const Eigen::MatrixXd& distances_;
  const SwitchingOptions& options_;
  std::vector<double> log_normaliser_;
  std::vector<double> sigmas_;
  std::vector<int> cell_sigma_;
};

ChainParameters initial_chain(const SwitchingOptions& options, double secondary_share) {
  ChainParameters chain;
  chain.model = options.dwell_model;
  chain.dwell = options.dwell;
  const double share = std::clamp(secondary_share, 1e-3, 0.5);
  if (chain.model == DwellModel::kEngaged) {
    chain.onset = share / (options.dwell * (1.0 - share) + share);
  } else {
    chain.release = 0.1;
    chain.onset = share * chain.release / (1.0 - share);
  }
  return chain;
}

struct KernelRun {
  KernelChoice primary, secondary;
  ChainParameters chain;
  ChainPosterior posterior;
  int iterations = 0;
};

// EM from one seed of the secondary's responsibilities.
KernelRun kernel_em(const KernelStage& stage, const SwitchingOptions& options,
                    Eigen::VectorXd secondary) {
  KernelRun run;
  run.chain = initial_chain(options, secondary.mean());
  LogEmissions emissions(secondary.size(), 2);
  double previous = -std::numeric_limits<double>::infinity();
  for (run.iterations = 1; run.iterations <= options.kernel_iterations; ++run.iterations) {
    std::tie(run.primary, run.secondary) = stage.pair(secondary);
    stage.emissions(run.primary, emissions.col(0));
    stage.emissions(run.secondary, emissions.col(1));
    run.posterior = forward_backward(emissions, run.chain);
    secondary = run.posterior.secondary;
    const double gain = run.posterior.log_likelihood - previous;
    previous = run.posterior.log_likelihood;
    update_chain(run.posterior, run.chain);
    if (gain < options.tolerance) break;
  }
  run.iterations = std::min(run.iterations, options.kernel_iterations);
  return run;
}

// The share `share` of steps with the lowest emission under the single fit, smoothed over a
// takeover's length: those most likely made by another controller.
Eigen::VectorXd seed_secondary(const Eigen::VectorXd& single_emission, double share, int dwell) {
  const Eigen::Index steps = single_emission.size();
  Eigen::VectorXd smoothed(steps);
  const int half = std::max(0, dwell / 2);
  for (Eigen::Index t = 0; t < steps; ++t) {
    const Eigen::Index from = std::max<Eigen::Index>(0, t - half);
    const Eigen::Index to = std::min<Eigen::Index>(steps - 1, t + half);
    smoothed(t) = single_emission.segment(from, to - from + 1).mean();
  }
  std::vector<double> sorted(smoothed.data(), smoothed.data() + steps);
  const auto rank = static_cast<std::size_t>(std::clamp<double>(
      std::floor(share * static_cast<double>(steps)), 0.0, static_cast<double>(steps - 1)));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(rank),
                   sorted.end());
  const double threshold = sorted[rank];
  Eigen::VectorXd seed(steps);
  for (Eigen::Index t = 0; t < steps; ++t) seed(t) = smoothed(t) <= threshold ? 1.0 : 0.0;
  return seed;
}

int chain_parameters(const ChainParameters& chain) {
  return chain.model == DwellModel::kEngaged ? 1 : 2;
}

}  // namespace

void SwitchingOptions::validate() const {
  const auto bad = [](const std::string& name, const std::string& value,
                      const std::string& expected) {
    throw InputError(describe_bad_value("switching", name, value, expected));
  };
  if (dwell < 1 || dwell > 1000) bad("dwell", std::to_string(dwell), "an integer in 1..1000");
  if (seed_shares.empty()) bad("seed_shares", "[]", "at least one share");
  for (const double share : seed_shares) {
    if (!(share > 0.0 && share < 1.0)) bad("seed_shares", format_double(share), "in (0, 1)");
  }
  if (kernel_iterations < 1) bad("kernel_iterations", std::to_string(kernel_iterations), ">= 1");
  if (lmdp_iterations < 1) bad("lmdp_iterations", std::to_string(lmdp_iterations), ">= 1");
  if (!(tolerance > 0.0)) bad("tolerance", format_double(tolerance), "> 0");
  if (kernel_gammas.empty()) bad("kernel_gammas", "[]", "at least one gamma");
  for (const double gamma : kernel_gammas) {
    if (!(gamma > 0.0) || !std::isfinite(gamma)) bad("kernel_gammas", format_double(gamma), "> 0");
  }
}

void SwitchingEvidence::begin(const Trajectory& trajectory,
                              const std::vector<FieldParameters>& support) {
  if (support.empty()) throw std::invalid_argument("switching: needs a discrete prior");
  trajectory_ = &trajectory;
  support_ = &support;
  distances_.resize(trajectory.size(), static_cast<Eigen::Index>(support.size()));
  observed_ = 0;
}

void SwitchingEvidence::observe(const StepEvidence& evidence) {
  if (trajectory_ == nullptr || evidence.index != observed_ ||
      evidence.distances.size() != distances_.cols()) {
    throw std::invalid_argument("SwitchingEvidence: steps must arrive in order after begin()");
  }
  distances_.row(observed_) = evidence.distances.transpose();
  ++observed_;
}

SwitchingResult fit_switching(const SwitchingEvidence& evidence, const SwitchingOptions& options) {
  options.validate();
  const Trajectory& trajectory = evidence.trajectory();
  const int steps = trajectory.size();
  if (evidence.observed() != steps || steps < 1) {
    throw std::invalid_argument("fit_switching: " + std::to_string(evidence.observed()) + " of " +
                                std::to_string(steps) + " steps observed");
  }
  const std::vector<FieldParameters>& support = evidence.support();
  const KernelStage stage(evidence, options);
  SwitchingResult result;

  // The single-controller kernel fit: the baseline and the source of the seeds.
  const KernelChoice single = stage.single(Eigen::VectorXd::Ones(steps));
  Eigen::VectorXd single_emission(steps);
  stage.emissions(single, single_emission);

  KernelRun best;
  bool have_best = false;
  for (const double share : options.seed_shares) {
    KernelRun run =
        kernel_em(stage, options, seed_secondary(single_emission, share, options.dwell));
    result.kernel_iterations += run.iterations;
    if (!have_best || run.posterior.log_likelihood > best.posterior.log_likelihood) {
      best = std::move(run);
      have_best = true;
    }
  }
  const auto cell_fit = [&](const KernelChoice& choice) {
    ControllerFit fit;
    fit.cell = choice.cell;
    fit.sigma = support[static_cast<std::size_t>(choice.cell)].sigma;
    fit.alpha = support[static_cast<std::size_t>(choice.cell)].alpha;
    fit.beta = kNaN;
    fit.gamma = stage.gamma(choice);
    return fit;
  };
  result.primary = cell_fit(best.primary);
  result.secondary = cell_fit(best.secondary);
  result.single = cell_fit(single);
  result.chain = best.chain;
  const int sigma_parameters = options.tie_sigma ? 1 : 2;
  result.parameters = sigma_parameters + 4 + chain_parameters(result.chain);
  result.single_parameters = 3;

  LogEmissions emissions(steps, 2);
  if (options.emissions == SwitchingEmissions::kKernel) {
    stage.emissions(best.primary, emissions.col(0));
    stage.emissions(best.secondary, emissions.col(1));
    result.single_log_likelihood = single_emission.sum();
    result.single_surprise = -single_emission;
  } else {
    // LMDP stage at the kernel stage's sigma(s): a weighted convex solve per controller (M),
    // forward-backward (E). Fields are evaluated once per sigma used.
    std::vector<std::unique_ptr<WeightedLmdpSteps>> tables;
    const auto table_at = [&](double sigma) -> const WeightedLmdpSteps& {
      for (const auto& table : tables) {
        if (table->sigma() == sigma) return *table;
      }
      tables.push_back(
          std::make_unique<WeightedLmdpSteps>(trajectory, sigma, options.field_evaluation));
      result.field_terms += tables.back()->field_terms();
      return *tables.back();
    };
    const WeightedLmdpSteps& primary_table = table_at(result.primary.sigma);
    const WeightedLmdpSteps& secondary_table = table_at(result.secondary.sigma);
    constexpr double kStartBeta = 1000.0;
    LmdpWeights primary_weights = lmdp_weights(result.primary.alpha, kStartBeta);
    LmdpWeights secondary_weights = lmdp_weights(result.secondary.alpha, kStartBeta);
    Eigen::VectorXd secondary = best.posterior.secondary;
    ChainParameters chain = best.chain;
    double previous = -std::numeric_limits<double>::infinity();
    for (result.lmdp_iterations = 1; result.lmdp_iterations <= options.lmdp_iterations;
         ++result.lmdp_iterations) {
      const Eigen::VectorXd primary_share = Eigen::VectorXd::Ones(steps) - secondary;
      primary_weights = fit_weighted_lmdp(primary_table, primary_share, primary_weights).weights;
      secondary_weights = fit_weighted_lmdp(secondary_table, secondary, secondary_weights).weights;
      emissions.col(0) = primary_table.log_probabilities(primary_weights);
      emissions.col(1) = secondary_table.log_probabilities(secondary_weights);
      const ChainPosterior posterior = forward_backward(emissions, chain);
      secondary = posterior.secondary;
      update_chain(posterior, chain);
      const double gain = posterior.log_likelihood - previous;
      previous = posterior.log_likelihood;
      if (gain < options.tolerance) break;
    }
    result.lmdp_iterations = std::min(result.lmdp_iterations, options.lmdp_iterations);
    result.chain = chain;
    const auto set_weights = [](ControllerFit& fit, const LmdpWeights& w) {
      fit.beta = w.sum();
      fit.alpha = w(0) / fit.beta;
    };
    set_weights(result.primary, primary_weights);
    set_weights(result.secondary, secondary_weights);

    const WeightedLmdpSteps& single_table = table_at(result.single.sigma);
    const WeightedLmdpFit single_fit = fit_weighted_lmdp(
        single_table, Eigen::VectorXd::Ones(steps), lmdp_weights(result.single.alpha, kStartBeta));
    set_weights(result.single, single_fit.weights);
    const Eigen::VectorXd single_log = single_table.log_probabilities(single_fit.weights);
    result.single_log_likelihood = single_log.sum();
    result.single_surprise = -single_log;
  }
  const ChainPosterior posterior = forward_backward(emissions, result.chain);
  result.p_secondary = posterior.secondary;
  result.log_likelihood = posterior.log_likelihood;
  result.segmentation = viterbi(emissions, result.chain);
  const double log_steps = std::log(static_cast<double>(steps));
  result.bic = -2.0 * result.log_likelihood + result.parameters * log_steps;
  result.single_bic = -2.0 * result.single_log_likelihood + result.single_parameters * log_steps;
  return result;
}

}  // namespace abcirl

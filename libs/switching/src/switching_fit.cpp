#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>

#include <abcirl/abc/forecast.h>
#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/switching/switching_fit.h>
#include <abcirl/switching/weighted_lmdp.h>

namespace abcirl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The exponential kernel as an emission: p(b_h | theta) = exp(-gamma d_h) / Z(gamma), d_h the
// distance between the boundary state of the observed heading and that of the RL heading of
// theta; Z(gamma) is the same for every cell and step (log_exponential_normaliser,
// abc/forecast.h).

struct KernelChoice {
  int cell = 0;
  int gamma = 0;  // index into the gamma grid
};

// The kernel stage on the grid: emissions -gamma d_ti - log Z(gamma) for a (cell, gamma) pair
// per controller; M-step = argmax of responsibility-weighted column sums.
class KernelStage {
 public:
  KernelStage(const SwitchingEvidence& evidence, const SwitchingFitOptions& options)
      : distances_(evidence.distances()), options_(options) {
    for (const double gamma : options.kernel_gammas) {
      log_normaliser_.push_back(log_exponential_normaliser(gamma));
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

  // M-step for both controllers: with tie_sigma the two cells share their sigma, with
  // tie_temperature their gamma. For each gamma the objective separates into the two
  // controllers' column sums, so the search is a loop over gammas and sigmas.
  std::pair<KernelChoice, KernelChoice> pair(const Eigen::VectorXd& secondary) const {
    const Eigen::VectorXd primary = Eigen::VectorXd::Ones(secondary.size()) - secondary;
    if (!options_.tie_temperature && !options_.tie_sigma) {
      return {single(primary), single(secondary)};
    }
    const Eigen::VectorXd sums_primary = distances_.transpose() * primary;
    const Eigen::VectorXd sums_secondary = distances_.transpose() * secondary;
    const double total_primary = primary.sum();
    const double total_secondary = secondary.sum();
    const std::size_t gammas = log_normaliser_.size();
    const Eigen::Index cells = sums_primary.size();
    // value(c, i, g) = -gamma_g S_c(i) - N_c log Z(gamma_g).
    const auto value = [&](int c, Eigen::Index i, std::size_t g) {
      const double gamma = options_.kernel_gammas[g];
      return c == 0 ? -gamma * sums_primary(i) - total_primary * log_normaliser_[g]
                    : -gamma * sums_secondary(i) - total_secondary * log_normaliser_[g];
    };
    const double none = -std::numeric_limits<double>::infinity();
    double best = none;
    std::pair<KernelChoice, KernelChoice> chosen;
    const std::size_t sigma_groups = options_.tie_sigma ? sigmas_.size() : 1;
    // Untied gamma with tied sigma: each controller's best gamma per cell, then per sigma.
    const std::size_t gamma_loops = options_.tie_temperature ? gammas : 1;
    for (std::size_t shared_gamma = 0; shared_gamma < gamma_loops; ++shared_gamma) {
      for (std::size_t s = 0; s < sigma_groups; ++s) {
        KernelChoice pick[2];
        double pick_value[2] = {none, none};
        for (Eigen::Index i = 0; i < cells; ++i) {
          if (options_.tie_sigma &&
              static_cast<std::size_t>(cell_sigma_[static_cast<std::size_t>(i)]) != s) {
            continue;
          }
          for (int c = 0; c < 2; ++c) {
            for (std::size_t g = 0; g < gammas; ++g) {
              if (options_.tie_temperature && g != shared_gamma) continue;
              const double v = value(c, i, g);
              if (v > pick_value[c]) {
                pick_value[c] = v;
                pick[c] = {static_cast<int>(i), static_cast<int>(g)};
              }
            }
          }
        }
        if (pick_value[0] + pick_value[1] > best) {
          best = pick_value[0] + pick_value[1];
          chosen = {pick[0], pick[1]};
        }
      }
    }
    return chosen;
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
  const SwitchingFitOptions& options_;
  std::vector<double> log_normaliser_;
  std::vector<double> sigmas_;
  std::vector<int> cell_sigma_;
};

ChainParameters initial_chain(const SwitchingFitOptions& options, double secondary_share) {
  ChainParameters chain;
  chain.model = options.dwell_model;
  chain.dwell = options.dwell;
  const double share = std::clamp(secondary_share, 1e-3, 0.5);
  if (chain.model == DwellModel::kEngaged) {
    chain.onset = share / (options.dwell * (1.0 - share) + share);
    chain.onset_near = chain.onset;
  } else {
    chain.release = 0.1;
    chain.onset = share * chain.release / (1.0 - share);
    chain.onset_near = chain.onset;
  }
  return chain;
}

// The study's rule starts takeovers only at triggered steps: with a trigger and a fixed
// untriggered onset, the chain's M-step leaves that one alone.
void fix_untriggered(const SwitchingFitOptions& options, const Triggers& triggers,
                     ChainParameters& chain) {
  if (!triggers.empty() && options.untriggered_onset >= 0.0)
    chain.onset = options.untriggered_onset;
}

struct KernelRun {
  KernelChoice primary, secondary;
  ChainParameters chain;
  ChainPosterior posterior;
  int iterations = 0;
};

// EM from one seed of the secondary's responsibilities, or from given cells (`start`: the
// first E-step uses them).
KernelRun kernel_em(const KernelStage& stage, const SwitchingFitOptions& options,
                    const Triggers& triggers, Eigen::VectorXd secondary,
                    const std::pair<KernelChoice, KernelChoice>* start = nullptr) {
  KernelRun run;
  run.chain = initial_chain(options, secondary.mean());
  fix_untriggered(options, triggers, run.chain);
  LogEmissions emissions(secondary.size(), 2);
  double previous = -std::numeric_limits<double>::infinity();
  for (run.iterations = 1; run.iterations <= options.kernel_iterations; ++run.iterations) {
    if (start != nullptr && run.iterations == 1) {
      std::tie(run.primary, run.secondary) = *start;
    } else {
      std::tie(run.primary, run.secondary) = stage.pair(secondary);
    }
    stage.emissions(run.primary, emissions.col(0));
    stage.emissions(run.secondary, emissions.col(1));
    run.posterior = forward_backward(emissions, run.chain, triggers);
    secondary = run.posterior.secondary;
    const double gain = run.posterior.log_likelihood - previous;
    previous = run.posterior.log_likelihood;
    update_chain(run.posterior, run.chain);
    fix_untriggered(options, triggers, run.chain);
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

void SwitchingFitOptions::validate() const {
  const auto bad = [](const std::string& name, const std::string& value,
                      const std::string& expected) {
    throw InputError(describe_bad_value("switching", name, value, expected));
  };
  if (dwell < 1 || dwell > 1000) bad("dwell", std::to_string(dwell), "an integer in 1..1000");
  for (const int candidate : dwell_candidates) {
    if (candidate < 1 || candidate > 1000) {
      bad("dwell_candidates", std::to_string(candidate), "integers in 1..1000");
    }
  }
  if (seed_shares.empty()) bad("seed_shares", "[]", "at least one share");
  for (const double share : seed_shares) {
    if (!(share > 0.0 && share < 1.0)) bad("seed_shares", format_double(share), "in (0, 1)");
  }
  if (kernel_iterations < 1) bad("kernel_iterations", std::to_string(kernel_iterations), ">= 1");
  if (lmdp_iterations < 1) bad("lmdp_iterations", std::to_string(lmdp_iterations), ">= 1");
  if (!(tolerance > 0.0)) bad("tolerance", format_double(tolerance), "> 0");
  if (!(untriggered_onset < 1.0)) {
    bad("untriggered_onset", format_double(untriggered_onset), "below 1 (negative: fitted)");
  }
  if (!(trigger_distance >= 0.0) || !std::isfinite(trigger_distance)) {
    bad("trigger_distance", format_double(trigger_distance), ">= 0 (0: no trigger)");
  }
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

SwitchingResult fit_switching(const SwitchingEvidence& evidence,
                              const SwitchingFitOptions& options) {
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
  // The observed trigger of each step: positions and obstacles only, never the labels.
  Triggers triggers;
  if (options.trigger_distance > 0.0) {
    for (int t = 0; t < steps; ++t) {
      const double distance =
          nearest_obstacle_distance(trajectory.transitions[static_cast<std::size_t>(t)].position,
                                    trajectory.obstacles[static_cast<std::size_t>(t)]);
      triggers.push_back(distance < options.trigger_distance ? 1 : 0);
    }
  }

  // The single-controller kernel fit: the baseline and the source of the seeds.
  const KernelChoice single = stage.single(Eigen::VectorXd::Ones(steps));
  Eigen::VectorXd single_emission(steps);
  stage.emissions(single, single_emission);

  // The kernel stage from every start, for the given dwell or each candidate dwell (the one
  // with the highest likelihood wins).
  std::vector<int> dwells = {options.dwell};
  if (options.dwell_model == DwellModel::kEngaged && !options.dwell_candidates.empty()) {
    dwells = options.dwell_candidates;
  }
  KernelRun best;
  bool have_best = false;
  for (const int dwell : dwells) {
    SwitchingFitOptions local = options;
    local.dwell = dwell;
    KernelRun best_of_dwell;
    bool have = false;
    for (const double share : options.seed_shares) {
      KernelRun run =
          kernel_em(stage, local, triggers, seed_secondary(single_emission, share, dwell));
      result.kernel_iterations += run.iterations;
      if (!have || run.posterior.log_likelihood > best_of_dwell.posterior.log_likelihood) {
        best_of_dwell = std::move(run);
        have = true;
      }
    }
    // The roles swapped: far from obstacles two controllers can choose alike, and then which
    // one is "primary" is a local optimum of EM; the start with the better likelihood wins.
    if (best_of_dwell.primary.cell != best_of_dwell.secondary.cell) {
      const std::pair<KernelChoice, KernelChoice> swapped{best_of_dwell.secondary,
                                                          best_of_dwell.primary};
      KernelRun run =
          kernel_em(stage, local, triggers, Eigen::VectorXd::Constant(steps, 0.1), &swapped);
      result.kernel_iterations += run.iterations;
      if (run.posterior.log_likelihood > best_of_dwell.posterior.log_likelihood) {
        best_of_dwell = std::move(run);
      }
    }
    if (!have_best || best_of_dwell.posterior.log_likelihood > best.posterior.log_likelihood) {
      best = std::move(best_of_dwell);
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
  const int temperature_parameters = options.tie_temperature ? 1 : 2;
  result.parameters = sigma_parameters + 2 + temperature_parameters +
                      chain_parameters(result.chain) + (triggers.empty() ? 0 : 1);
  result.single_parameters = 3;

  LogEmissions emissions(steps, 2);
  const bool lmdp_emissions = options.emissions == SwitchingEmissions::kLmdp;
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
  const auto set_weights = [](ControllerFit& fit, const LmdpWeights& w) {
    fit.beta = w.sum();
    fit.alpha = w(0) / fit.beta;
  };
  constexpr double kStartBeta = 1000.0;
  if (!lmdp_emissions) {
    stage.emissions(best.primary, emissions.col(0));
    stage.emissions(best.secondary, emissions.col(1));
    result.single_log_likelihood = single_emission.sum();
    result.single_surprise = -single_emission;
  }
  if (lmdp_emissions || options.refine_thetas) {
    // LMDP stage at the kernel stage's sigma(s): a weighted convex solve per controller (M),
    // then, for LMDP emissions, forward-backward (E); for kernel emissions the M-step alone
    // turns the kernel stage's responsibilities into continuous thetas. Fields are evaluated
    // once per sigma used.
    const WeightedLmdpSteps& primary_table = table_at(result.primary.sigma);
    const WeightedLmdpSteps& secondary_table = table_at(result.secondary.sigma);
    Eigen::VectorXd secondary = best.posterior.secondary;
    // The starting beta: the best of a coarse scan at the kernel stage's alphas on every 8th
    // step. The optimum lies anywhere in 1e2..1e5 (docs/model.md 6), and each Newton step
    // from far away costs a pass over all steps; the scan costs about one.
    double start_beta = kStartBeta;
    {
      Eigen::VectorXd sample_primary = Eigen::VectorXd::Zero(steps);
      Eigen::VectorXd sample_secondary = Eigen::VectorXd::Zero(steps);
      for (int t = 0; t < steps; t += 8) {
        sample_primary(t) = 1.0 - secondary(t);
        sample_secondary(t) = secondary(t);
      }
      double best_nll = std::numeric_limits<double>::infinity();
      for (const double beta : {1e2, 3e2, 1e3, 3e3, 1e4, 3e4, 1e5}) {
        const double nll =
            primary_table
                .evaluate(lmdp_weights(result.primary.alpha, beta), sample_primary, false, 1e-6)
                .nll +
            secondary_table
                .evaluate(lmdp_weights(result.secondary.alpha, beta), sample_secondary, false, 1e-6)
                .nll;
        if (nll < best_nll) {
          best_nll = nll;
          start_beta = beta;
        }
      }
    }
    LmdpWeights primary_weights = lmdp_weights(result.primary.alpha, start_beta);
    LmdpWeights secondary_weights = lmdp_weights(result.secondary.alpha, start_beta);
    ChainParameters chain = best.chain;
    double previous = -std::numeric_limits<double>::infinity();
    for (result.lmdp_iterations = 1; result.lmdp_iterations <= options.lmdp_iterations;
         ++result.lmdp_iterations) {
      const Eigen::VectorXd primary_share = Eigen::VectorXd::Ones(steps) - secondary;
      if (options.tie_temperature) {
        const auto fits =
            fit_tied_lmdp(primary_table, primary_share, secondary_table, secondary,
                          primary_weights(0) / primary_weights.sum(),
                          secondary_weights(0) / secondary_weights.sum(), primary_weights.sum());
        primary_weights = fits.first.weights;
        secondary_weights = fits.second.weights;
        result.lmdp_evaluations += 2 * fits.first.evaluations;
      } else {
        const WeightedLmdpFit primary_fit =
            fit_weighted_lmdp(primary_table, primary_share, primary_weights);
        const WeightedLmdpFit secondary_fit =
            fit_weighted_lmdp(secondary_table, secondary, secondary_weights);
        primary_weights = primary_fit.weights;
        secondary_weights = secondary_fit.weights;
        result.lmdp_evaluations += primary_fit.evaluations + secondary_fit.evaluations;
      }
      if (!lmdp_emissions) break;
      emissions.col(0) = primary_table.log_probabilities(primary_weights);
      emissions.col(1) = secondary_table.log_probabilities(secondary_weights);
      const ChainPosterior posterior = forward_backward(emissions, chain, triggers);
      secondary = posterior.secondary;
      update_chain(posterior, chain);
      fix_untriggered(options, triggers, chain);
      const double gain = posterior.log_likelihood - previous;
      previous = posterior.log_likelihood;
      if (gain < options.tolerance) break;
    }
    result.lmdp_iterations = std::min(result.lmdp_iterations, options.lmdp_iterations);
    if (lmdp_emissions) result.chain = chain;
    set_weights(result.primary, primary_weights);
    set_weights(result.secondary, secondary_weights);
  }
  if (lmdp_emissions) {
    const WeightedLmdpSteps& single_table = table_at(result.single.sigma);
    const WeightedLmdpFit single_fit = fit_weighted_lmdp(
        single_table, Eigen::VectorXd::Ones(steps), lmdp_weights(result.single.alpha, kStartBeta));
    set_weights(result.single, single_fit.weights);
    result.lmdp_evaluations += single_fit.evaluations;
    const Eigen::VectorXd single_log = single_table.log_probabilities(single_fit.weights);
    result.single_log_likelihood = single_log.sum();
    result.single_surprise = -single_log;
  }
  const ChainPosterior posterior = forward_backward(emissions, result.chain, triggers);
  result.p_secondary = posterior.secondary;
  result.log_likelihood = posterior.log_likelihood;
  result.segmentation = viterbi(emissions, result.chain, triggers);
  const double log_steps = std::log(static_cast<double>(steps));
  result.bic = -2.0 * result.log_likelihood + result.parameters * log_steps;
  result.single_bic = -2.0 * result.single_log_likelihood + result.single_parameters * log_steps;
  return result;
}

}  // namespace abcirl

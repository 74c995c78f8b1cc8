#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>

#include "kernel_stage.h"
#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/switching/semi_markov.h>
#include <abcirl/switching/switching_fit.h>
#include <abcirl/switching/weighted_lmdp.h>

namespace abcirl {
namespace {

using switching_detail::KernelChoice;
using switching_detail::KernelRun;
using switching_detail::KernelStage;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
  if (models.empty()) bad("models", "[]", "at least one takeover rule");
  for (std::size_t i = 0; i < models.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (models[i] == models[j]) bad("models", std::string(to_string(models[i])), "each once");
    }
  }
  if (learned_separation < 1) {
    bad("learned_separation", std::to_string(learned_separation), "an integer >= 1");
  }
  if (!(learned_tolerance > 0.0)) {
    bad("learned_tolerance", format_double(learned_tolerance), "> 0");
  }
  if (dwell_cap < 2 || dwell_cap > 1000) {
    bad("dwell_cap", std::to_string(dwell_cap), "an integer in 2..1000");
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

TakeoverModel parse_takeover_model(std::string_view name) {
  if (name == "fixed") return TakeoverModel::kFixed;
  if (name == "negative-binomial") return TakeoverModel::kNegativeBinomial;
  if (name == "nonparametric") return TakeoverModel::kNonparametric;
  throw InputError(describe_bad_value("switching", "takeover model", "'" + std::string(name) + "'",
                                      "fixed, negative-binomial or nonparametric"));
}

std::string_view to_string(TakeoverModel model) {
  switch (model) {
    case TakeoverModel::kFixed:
      return "fixed";
    case TakeoverModel::kNegativeBinomial:
      return "negative-binomial";
    case TakeoverModel::kNonparametric:
      break;
  }
  return "nonparametric";
}

namespace {

// The fixed rule's kernel stage from every start, for the given dwell or each candidate dwell
// (the one with the highest likelihood wins).
KernelRun fixed_rule_stage(const KernelStage& stage, const SwitchingFitOptions& options,
                           const Triggers& triggers, const Eigen::VectorXd& single_emission,
                           int& iterations) {
  const auto steps = single_emission.size();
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
      KernelRun run = switching_detail::fixed_rule_em(
          stage, local, triggers, switching_detail::seed_secondary(single_emission, share, dwell));
      iterations += run.iterations;
      if (!have || run.log_likelihood > best_of_dwell.log_likelihood) {
        best_of_dwell = std::move(run);
        have = true;
      }
    }
    // The roles swapped: far from obstacles two controllers can choose alike, and then which
    // one is "primary" is a local optimum of EM; the start with the better likelihood wins.
    if (best_of_dwell.primary.cell != best_of_dwell.secondary.cell) {
      const std::pair<KernelChoice, KernelChoice> swapped{best_of_dwell.secondary,
                                                          best_of_dwell.primary};
      KernelRun run = switching_detail::fixed_rule_em(
          stage, local, triggers, Eigen::VectorXd::Constant(steps, 0.1), &swapped);
      iterations += run.iterations;
      if (run.log_likelihood > best_of_dwell.log_likelihood) best_of_dwell = std::move(run);
    }
    if (!have_best || best_of_dwell.log_likelihood > best.log_likelihood) {
      best = std::move(best_of_dwell);
      have_best = true;
    }
  }
  return best;
}

// The fixed rule as a semi-Markov chain: its onset probability at every step and its dwell
// (exactly `dwell` decisions). Empty dwell for the two-state chain, which is not one.
Eigen::VectorXd fixed_rule_onsets(const ChainParameters& chain, const Triggers& triggers,
                                  Eigen::Index steps) {
  Eigen::VectorXd onset(steps);
  for (Eigen::Index t = 0; t < steps; ++t) {
    const bool near = !triggers.empty() && triggers[static_cast<std::size_t>(t)] != 0;
    onset(t) = near ? chain.onset_near : chain.onset;
  }
  return onset;
}

Eigen::VectorXd fixed_rule_dwell(const ChainParameters& chain) {
  if (chain.model != DwellModel::kEngaged) return {};
  Eigen::VectorXd dwell = Eigen::VectorXd::Zero(chain.dwell);
  dwell(chain.dwell - 1) = 1.0;
  return dwell;
}

// A broad negative binomial dwell of mean `mean` (r = 2), where the learned rules start.
KernelRun broad_dwell(KernelRun start, const SwitchingFitOptions& options, double mean) {
  start.negative_binomial = {2.0, 2.0 / (2.0 + std::max(1.0, mean - 1.0))};
  start.dwell = negative_binomial_dwell(start.negative_binomial, options.dwell_cap);
  return start;
}

// A learned rule's start from the fixed rule's fit: its cells and responsibilities, the
// logistic hazard fitted to its expected onsets.
KernelRun fixed_rule_start(const KernelStage& stage, const SwitchingFitOptions& options,
                           const KernelRun& fixed, const Triggers& triggers,
                           const Eigen::VectorXd& distance) {
  const Eigen::Index steps = distance.size();
  KernelRun start = broad_dwell(
      fixed, options, fixed.chain.model == DwellModel::kEngaged ? fixed.chain.dwell : 10.0);
  const Eigen::VectorXd fixed_dwell = fixed_rule_dwell(fixed.chain);
  if (fixed_dwell.size() > 0) {
    LogEmissions emissions(steps, 2);
    stage.emissions(fixed.primary, emissions.col(0));
    stage.emissions(fixed.secondary, emissions.col(1));
    const SemiMarkovPosterior posterior = semi_markov_forward_backward(
        emissions, fixed_rule_onsets(fixed.chain, triggers, steps), fixed_dwell);
    start.hazard = fit_logistic_hazard(distance, posterior.free, posterior.onset, {});
  } else {
    start.hazard = {std::log(fixed.chain.onset / (1.0 - fixed.chain.onset)), 0.0};
  }
  return start;
}

// A learned rule's start from the pair of cells that best explains the steps as a static
// mixture (a share 0.15 of the steps from the second), one of them the single fit's cell and
// the other at its sigma, at the single fit's gamma: near obstacles the two controllers
// differ, and this finds a second controller that the single fit's worst-explained steps do
// not point to. The first E-step uses the pair with a broad dwell and a hazard of 0.2 at
// distance 1, falling with distance.
KernelRun mixture_start(const KernelStage& stage, const SwitchingFitOptions& options,
                        const KernelChoice& single, const Eigen::VectorXd& single_emission,
                        const std::vector<FieldParameters>& support) {
  const Eigen::Index steps = single_emission.size();
  constexpr double kShare = 0.15;
  const double sigma = support[static_cast<std::size_t>(single.cell)].sigma;
  Eigen::VectorXd other(steps);
  double best = -std::numeric_limits<double>::infinity();
  std::pair<KernelChoice, KernelChoice> chosen{single, single};
  for (std::size_t cell = 0; cell < support.size(); ++cell) {
    if (support[cell].sigma != sigma || !stage.separated(static_cast<int>(cell), single.cell)) {
      continue;
    }
    const KernelChoice candidate{static_cast<int>(cell), single.gamma};
    stage.emissions(candidate, other);
    for (const bool single_is_primary : {true, false}) {
      const double minority = std::log(kShare), majority = std::log1p(-kShare);
      double total = 0.0;
      for (Eigen::Index t = 0; t < steps; ++t) {
        const double a = (single_is_primary ? majority : minority) + single_emission(t);
        const double b = (single_is_primary ? minority : majority) + other(t);
        total += std::max(a, b) + std::log1p(std::exp(-std::abs(a - b)));
      }
      if (total > best) {
        best = total;
        chosen = single_is_primary ? std::pair{single, candidate} : std::pair{candidate, single};
      }
    }
  }
  KernelRun start;
  std::tie(start.primary, start.secondary) = chosen;
  start.secondary_probability = Eigen::VectorXd::Constant(steps, kShare);
  start.hazard = {std::log(0.2 / 0.8) + 2.0, -2.0};
  return broad_dwell(std::move(start), options, static_cast<double>(options.dwell));
}

// A learned rule's EM: a short run from every start and from the best with the roles swapped,
// then the best of those to convergence. Two labellings of similar likelihood (which
// controller is the primary) separate within the short runs; each run to convergence
// would cost several times more.
KernelRun learned_rule_stage(const KernelStage& stage, const SwitchingFitOptions& options,
                             TakeoverModel model, const Eigen::VectorXd& distance,
                             const std::vector<KernelRun>& starts, int& iterations) {
  constexpr int kShortRun = 10;
  const auto em = [&](const KernelRun& start, int max_iterations) {
    KernelRun run =
        switching_detail::learned_rule_em(stage, options, model, distance, start, max_iterations);
    iterations += run.iterations;
    return run;
  };
  KernelRun best;
  bool have = false;
  for (const KernelRun& start : starts) {
    KernelRun run = em(start, kShortRun);
    if (!have || run.log_likelihood > best.log_likelihood) {
      best = std::move(run);
      have = true;
    }
  }
  if (best.primary.cell != best.secondary.cell) {
    KernelRun swapped = best;
    std::swap(swapped.primary, swapped.secondary);
    swapped.secondary_probability =
        Eigen::VectorXd::Ones(distance.size()) - best.secondary_probability;
    KernelRun run = em(swapped, kShortRun);
    if (run.log_likelihood > best.log_likelihood) best = std::move(run);
  }
  return best.iterations < kShortRun ? best : em(best, options.kernel_iterations);
}

}  // namespace

namespace {

int chain_parameter_count(const SwitchingFitOptions& options, TakeoverModel model,
                          const ChainParameters& chain, bool triggered) {
  switch (model) {
    case TakeoverModel::kFixed:
      return chain_parameters(chain) + (triggered ? 1 : 0) +
             (options.dwell_candidates.empty() ? 0 : 1);
    case TakeoverModel::kNegativeBinomial:
      return 2 + 2;  // hazard intercept and slope, r and p
    case TakeoverModel::kNonparametric:
      break;
  }
  return 2 + options.dwell_cap - 1;
}

// One rule's final E-step and Viterbi labels on its kernel emissions.
RuleFit finish_rule(const KernelStage& stage, const SwitchingFitOptions& options,
                    TakeoverModel model, const KernelRun& run, const Triggers& triggers,
                    const Eigen::VectorXd& distance, int controller_parameters) {
  const Eigen::Index steps = distance.size();
  RuleFit fit;
  fit.model = model;
  fit.primary.cell = run.primary.cell;
  fit.primary.gamma = stage.gamma(run.primary);
  fit.secondary.cell = run.secondary.cell;
  fit.secondary.gamma = stage.gamma(run.secondary);
  LogEmissions emissions(steps, 2);
  stage.emissions(run.primary, emissions.col(0));
  stage.emissions(run.secondary, emissions.col(1));
  fit.chain = run.chain;
  if (model == TakeoverModel::kFixed) {
    const ChainPosterior posterior = forward_backward(emissions, run.chain, triggers);
    fit.p_secondary = posterior.secondary;
    fit.log_likelihood = posterior.log_likelihood;
    fit.segmentation = viterbi(emissions, run.chain, triggers);
    fit.dwell = fixed_rule_dwell(run.chain);
  } else {
    Eigen::VectorXd onset(steps);
    for (Eigen::Index t = 0; t < steps; ++t) onset(t) = run.hazard.probability(distance(t));
    const SemiMarkovPosterior posterior = semi_markov_forward_backward(emissions, onset, run.dwell);
    fit.p_secondary = posterior.secondary;
    fit.log_likelihood = posterior.log_likelihood;
    fit.segmentation = semi_markov_viterbi(emissions, onset, run.dwell);
    fit.hazard = run.hazard;
    fit.negative_binomial = run.negative_binomial;
    fit.dwell = run.dwell;
  }
  fit.parameters =
      controller_parameters + chain_parameter_count(options, model, run.chain, !triggers.empty());
  fit.bic = -2.0 * fit.log_likelihood +
            fit.parameters * std::log(static_cast<double>(std::max<Eigen::Index>(steps, 1)));
  return fit;
}

}  // namespace

namespace {

void set_weights(ControllerFit& fit, const LmdpWeights& w) {
  fit.beta = w.sum();
  fit.alpha = w(0) / fit.beta;
}

// The starting beta of the LMDP stage: the best of a coarse scan at the kernel stage's alphas
// on every 8th step. The optimum lies anywhere in 1e2..1e5 (docs/model.md 6), and each Newton
// step from far away costs a pass over all steps; the scan costs about one.
double start_beta(const WeightedLmdpSteps& primary_table, const WeightedLmdpSteps& secondary_table,
                  double primary_alpha, double secondary_alpha, const Eigen::VectorXd& secondary) {
  const Eigen::Index steps = secondary.size();
  Eigen::VectorXd sample_primary = Eigen::VectorXd::Zero(steps);
  Eigen::VectorXd sample_secondary = Eigen::VectorXd::Zero(steps);
  for (Eigen::Index t = 0; t < steps; t += 8) {
    sample_primary(t) = 1.0 - secondary(t);
    sample_secondary(t) = secondary(t);
  }
  double best_nll = std::numeric_limits<double>::infinity();
  double best = 1000.0;
  for (const double beta : {1e2, 3e2, 1e3, 3e3, 1e4, 3e4, 1e5}) {
    const double nll =
        primary_table.evaluate(lmdp_weights(primary_alpha, beta), sample_primary, false, 1e-6).nll +
        secondary_table.evaluate(lmdp_weights(secondary_alpha, beta), sample_secondary, false, 1e-6)
            .nll;
    if (nll < best_nll) {
      best_nll = nll;
      best = beta;
    }
  }
  return best;
}

// The chosen rule's E-step on LMDP emissions: the fixed rule's chain is updated (its onsets),
// a learned rule's hazard and dwell are kept from the kernel stage.
struct LmdpEStep {
  const SwitchingFitOptions& options;
  const Triggers& triggers;
  const Eigen::VectorXd& distance;
  RuleFit& rule;

  double operator()(const LogEmissions& emissions, Eigen::VectorXd& secondary) const {
    if (rule.model == TakeoverModel::kFixed) {
      const ChainPosterior posterior = forward_backward(emissions, rule.chain, triggers);
      secondary = posterior.secondary;
      switching_detail::fixed_rule_m_step(options, triggers, posterior, rule.chain);
      return posterior.log_likelihood;
    }
    Eigen::VectorXd onset(distance.size());
    for (Eigen::Index t = 0; t < distance.size(); ++t) {
      onset(t) = rule.hazard.probability(distance(t));
    }
    const SemiMarkovPosterior posterior =
        semi_markov_forward_backward(emissions, onset, rule.dwell);
    secondary = posterior.secondary;
    return posterior.log_likelihood;
  }
};

// The LMDP stage at the kernel stage's sigma(s) (docs/switching.md, "The fit" 3): a weighted
// convex solve per controller (M), then, for LMDP emissions, the chosen rule's E-step; for
// kernel emissions the M-step alone turns the kernel stage's responsibilities into continuous
// thetas. `emissions` ends as the final emissions.
void lmdp_stage(const SwitchingFitOptions& options, const WeightedLmdpSteps& primary_table,
                const WeightedLmdpSteps& secondary_table, const LmdpEStep& e_step,
                LogEmissions& emissions, SwitchingResult& result) {
  const bool lmdp_emissions = options.emissions == SwitchingEmissions::kLmdp;
  const Eigen::Index steps = emissions.rows();
  Eigen::VectorXd secondary = e_step.rule.p_secondary;
  const double beta = start_beta(primary_table, secondary_table, result.primary.alpha,
                                 result.secondary.alpha, secondary);
  LmdpWeights primary_weights = lmdp_weights(result.primary.alpha, beta);
  LmdpWeights secondary_weights = lmdp_weights(result.secondary.alpha, beta);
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
    const double log_likelihood = e_step(emissions, secondary);
    const double gain = log_likelihood - previous;
    previous = log_likelihood;
    if (gain < options.tolerance) break;
  }
  result.lmdp_iterations = std::min(result.lmdp_iterations, options.lmdp_iterations);
  set_weights(result.primary, primary_weights);
  set_weights(result.secondary, secondary_weights);
}

// The chosen rule's thetas (the LMDP stage), the single fit's baseline, and the final labels.
void fit_thetas(const Trajectory& trajectory, const SwitchingFitOptions& options,
                const Triggers& triggers, const Eigen::VectorXd& distance, const KernelStage& stage,
                const KernelRun& chosen_run, const Eigen::VectorXd& single_emission,
                RuleFit& chosen, SwitchingResult& result) {
  const int steps = trajectory.size();
  LogEmissions emissions(steps, 2);
  stage.emissions(chosen_run.primary, emissions.col(0));
  stage.emissions(chosen_run.secondary, emissions.col(1));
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
  if (!lmdp_emissions) {
    result.single_log_likelihood = single_emission.sum();
    result.single_surprise = -single_emission;
  }
  // Fields are evaluated once per sigma used.
  if (lmdp_emissions || options.refine_thetas) {
    const LmdpEStep e_step{options, triggers, distance, chosen};
    lmdp_stage(options, table_at(result.primary.sigma), table_at(result.secondary.sigma), e_step,
               emissions, result);
  }
  result.p_secondary = chosen.p_secondary;
  result.log_likelihood = chosen.log_likelihood;
  result.segmentation = chosen.segmentation;
  if (!lmdp_emissions) return;
  constexpr double kStartBeta = 1000.0;
  const WeightedLmdpSteps& single_table = table_at(result.single.sigma);
  const WeightedLmdpFit single_fit = fit_weighted_lmdp(
      single_table, Eigen::VectorXd::Ones(steps), lmdp_weights(result.single.alpha, kStartBeta));
  set_weights(result.single, single_fit.weights);
  result.lmdp_evaluations += single_fit.evaluations;
  const Eigen::VectorXd single_log = single_table.log_probabilities(single_fit.weights);
  result.single_log_likelihood = single_log.sum();
  result.single_surprise = -single_log;
  if (chosen.model == TakeoverModel::kFixed) {
    result.chain = chosen.chain;
    const ChainPosterior posterior = forward_backward(emissions, chosen.chain, triggers);
    result.p_secondary = posterior.secondary;
    result.log_likelihood = posterior.log_likelihood;
    result.segmentation = viterbi(emissions, chosen.chain, triggers);
    return;
  }
  Eigen::VectorXd onset(steps);
  for (int t = 0; t < steps; ++t) onset(t) = chosen.hazard.probability(distance(t));
  const SemiMarkovPosterior posterior =
      semi_markov_forward_backward(emissions, onset, chosen.dwell);
  result.p_secondary = posterior.secondary;
  result.log_likelihood = posterior.log_likelihood;
  result.segmentation = semi_markov_viterbi(emissions, onset, chosen.dwell);
}

// Every rule of options.models on the kernel emissions: its run and its RuleFit (in
// result.rules, same order).
std::vector<KernelRun> fit_rules(const KernelStage& stage, const SwitchingFitOptions& options,
                                 const KernelRun& fixed, const Triggers& triggers,
                                 const Eigen::VectorXd& distance, const KernelChoice& single,
                                 const Eigen::VectorXd& single_emission,
                                 const std::vector<FieldParameters>& support,
                                 SwitchingResult& result) {
  const int controller_parameters =
      (options.tie_sigma ? 1 : 2) + 2 + (options.tie_temperature ? 1 : 2);
  const KernelRun* learned = nullptr;  // the last learned rule: the next one starts from it
  std::vector<KernelRun> runs;
  runs.reserve(options.models.size());
  for (const TakeoverModel model : options.models) {
    if (model == TakeoverModel::kFixed) {
      runs.push_back(fixed);
    } else {
      // The first learned rule starts from the fixed rule's fit and from the mixture start;
      // the next from the previous learned rule's fit.
      std::vector<KernelRun> starts;
      if (learned != nullptr) {
        starts.push_back(*learned);
      } else {
        starts.push_back(fixed_rule_start(stage, options, fixed, triggers, distance));
        starts.push_back(mixture_start(stage, options, single, single_emission, support));
      }
      runs.push_back(
          learned_rule_stage(stage, options, model, distance, starts, result.kernel_iterations));
      learned = &runs.back();
    }
    result.rules.push_back(
        finish_rule(stage, options, model, runs.back(), triggers, distance, controller_parameters));
  }
  return runs;
}

}  // namespace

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
  // What the trajectory shows at each decision (positions and obstacles only, never the
  // labels): the distance to the nearest obstacle, and the fixed rule's trigger.
  Eigen::VectorXd distance(steps);
  Triggers triggers;
  for (int t = 0; t < steps; ++t) {
    const auto i = static_cast<std::size_t>(t);
    distance(t) =
        nearest_obstacle_distance(trajectory.transitions[i].position, trajectory.obstacles[i]);
    if (options.trigger_distance > 0.0) {
      triggers.push_back(distance(t) < options.trigger_distance ? 1 : 0);
    }
  }
  // The single-controller kernel fit: the baseline and the source of the seeds.
  const KernelChoice single = stage.single(Eigen::VectorXd::Ones(steps));
  Eigen::VectorXd single_emission(steps);
  stage.emissions(single, single_emission);

  const KernelRun fixed =
      fixed_rule_stage(stage, options, triggers, single_emission, result.kernel_iterations);
  std::vector<KernelRun> runs = fit_rules(stage, options, fixed, triggers, distance, single,
                                          single_emission, support, result);
  for (std::size_t r = 1; r < result.rules.size(); ++r) {
    if (result.rules[r].bic < result.rules[result.rule].bic) result.rule = r;
  }
  RuleFit& chosen = result.rules[result.rule];
  const KernelRun& chosen_run = runs[result.rule];
  const auto cell_fit = [&](const KernelChoice& choice) {
    ControllerFit fit;
    fit.cell = choice.cell;
    fit.sigma = support[static_cast<std::size_t>(choice.cell)].sigma;
    fit.alpha = support[static_cast<std::size_t>(choice.cell)].alpha;
    fit.beta = kNaN;
    fit.gamma = stage.gamma(choice);
    return fit;
  };
  for (std::size_t r = 0; r < result.rules.size(); ++r) {
    result.rules[r].primary = cell_fit(runs[r].primary);
    result.rules[r].secondary = cell_fit(runs[r].secondary);
  }
  result.primary = chosen.primary;
  result.secondary = chosen.secondary;
  result.single = cell_fit(single);
  result.chain = fixed.chain;
  result.parameters = chosen.parameters;
  result.single_parameters = 3;
  fit_thetas(trajectory, options, triggers, distance, stage, chosen_run, single_emission, chosen,
             result);
  const double log_steps = std::log(static_cast<double>(steps));
  result.bic = -2.0 * result.log_likelihood + result.parameters * log_steps;
  result.single_bic = -2.0 * result.single_log_likelihood + result.single_parameters * log_steps;
  return result;
}

}  // namespace abcirl

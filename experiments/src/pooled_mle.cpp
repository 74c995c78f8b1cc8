#include <abcirl/experiments/pooled_mle.h>
#include <abcirl/likelihood/likelihood_scheme.h>
#include <abcirl/likelihood/pooled_mle.h>

#include <chrono>
#include <cmath>

namespace abcirl {
namespace {

Measured measured(double value, const std::string& why) {
  return std::isfinite(value) ? Measured::of(value) : Measured::missing(why);
}

EstimateRow row_of(const PooledFit& fit, Subset subset) {
  EstimateRow row;
  row.method = "mle";
  row.subset = subset;
  row.n_steps = fit.n_steps;
  const std::string why = fit.note.empty() ? "no estimate" : fit.note;
  row.sigma = measured(fit.sigma, why);
  row.alpha = measured(fit.alpha, why);
  row.beta = measured(fit.beta, why);
  const std::string se_why = fit.se_note.empty() ? why : fit.se_note;
  row.se_sigma = measured(fit.se_sigma, se_why);
  row.se_alpha = measured(fit.se_alpha, se_why);
  row.se_log_beta = measured(fit.se_log_beta, se_why);
  row.nll = measured(fit.nll, why);
  row.status = fit.status;
  row.evaluations = fit.nll_evaluations;
  row.note = fit.note;
  return row;
}

}  // namespace

std::vector<EstimateRow> pooled_mle_rows(const Trajectory& trajectory,
                                         const std::vector<std::unique_ptr<Scheme>>& schemes,
                                         FieldEvaluation evaluation,
                                         std::vector<TimingRow>& timings) {
  const LikelihoodScheme* likelihood = nullptr;
  for (const auto& scheme : schemes) {
    if (const auto* found = dynamic_cast<const LikelihoodScheme*>(scheme.get())) likelihood = found;
  }
  LikelihoodOptions options;
  options.field_evaluation = evaluation;
  std::vector<EstimateRow> rows;
  for (const Subset subset : {Subset::kAll, Subset::kPrimary, Subset::kSecondary}) {
    std::vector<int> steps;
    if (subset == Subset::kAll) {
      steps = all_steps(trajectory);
    } else {
      steps = steps_of(trajectory, subset == Subset::kPrimary ? ControllerRole::kPrimary
                                                            : ControllerRole::kSecondary);
    }
    if (steps.empty()) continue;
    if (subset == Subset::kAll && likelihood) {
      rows.push_back(row_of(likelihood->fit(), subset));  // timed with the scheme
      continue;
    }
    if (subset == Subset::kPrimary && steps.size() == trajectory.transitions.size() &&
        !rows.empty()) {
      rows.push_back(rows.front());  // Experiment 1: the primary made every step
      rows.back().subset = subset;
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    const PooledFit fit = fit_pooled_mle(trajectory, steps, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    timings.push_back({"mle", std::string("fit:") + std::string(to_string(subset)), seconds,
                       fit.nll_evaluations});
    rows.push_back(row_of(fit, subset));
  }
  return rows;
}

}  // namespace abcirl

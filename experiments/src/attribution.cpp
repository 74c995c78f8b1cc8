#include <chrono>
#include <cmath>
#include <limits>

#include <abcirl/abc/prior.h>
#include <abcirl/core/format.h>
#include <abcirl/experiments/attribution.h>
#include <abcirl/switching/attribution.h>

namespace abcirl {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string na_or(double value) { return format_or_na(value); }

// The labelled pooled MLE of one subset, when the run has it.
const EstimateRow* mle_of(const std::vector<EstimateRow>& mle, Subset subset) {
  for (const EstimateRow& row : mle) {
    if (row.method == "mle" && row.subset == subset) return &row;
  }
  return nullptr;
}

std::string measured_or_na(const EstimateRow* row, Measured EstimateRow::*field) {
  return row != nullptr ? cell(row->*field) : "n/a";
}

}  // namespace

SwitchingAnalysis::SwitchingAnalysis(const Trajectory& trajectory,
                                     const std::vector<FieldParameters>& support,
                                     SwitchingFitOptions options)
    : options_(std::move(options)) {
  options_.validate();
  evidence_.begin(trajectory, support);
}

void SwitchingAnalysis::observe(const StepEvidence& evidence) {
  const auto start = std::chrono::steady_clock::now();
  evidence_.observe(evidence);
  seconds_ += seconds_since(start);
}

const SwitchingResult& SwitchingAnalysis::finish() {
  if (!result_) {
    const auto start = std::chrono::steady_clock::now();
    result_ = fit_switching(evidence_, options_);
    seconds_ += seconds_since(start);
  }
  return *result_;
}

SwitchingResult SwitchingAnalysis::refit(const SwitchingFitOptions& options) const {
  return fit_switching(evidence_, options);
}

Trajectory relabelled_by_switching(const Trajectory& trajectory, const GridPrior& prior,
                                   FieldEvaluation field_evaluation,
                                   const SwitchingFitOptions& options) {
  class NoPosteriors : public PosteriorSink {
   public:
    void consume(std::size_t, const StepEvidence&, const StepPosterior&, int) override {}
  };
  SwitchingAnalysis switching(trajectory, prior.support(), options);
  std::vector<std::unique_ptr<Scheme>> no_schemes;
  NoPosteriors sink;
  run_inference(trajectory, prior, no_schemes, field_evaluation, sink, nullptr, &switching);
  const SwitchingResult& result = switching.finish();
  Trajectory relabelled = trajectory;
  for (std::size_t t = 0; t < relabelled.transitions.size(); ++t) {
    relabelled.transitions[t].controller =
        result.segmentation[t] ? ControllerRole::kSecondary : ControllerRole::kPrimary;
  }
  relabelled.controllers_known = true;
  return relabelled;
}

std::string switching_model_label(const SwitchingFitOptions& options) {
  std::string label(to_string(options.dwell_model));
  if (options.dwell_model == DwellModel::kEngaged) {
    label += options.dwell_candidates.empty() ? ":dwell=" + std::to_string(options.dwell)
                                              : std::string(":dwell=fitted");
  }
  if (options.trigger_distance > 0.0)
    label += ":trigger=" + format_double(options.trigger_distance);
  label += options.emissions == SwitchingEmissions::kKernel ? "/kernel" : "/lmdp";
  return label;
}

std::string switching_rule_label(const SwitchingFitOptions& options, TakeoverModel model) {
  if (model == TakeoverModel::kFixed) return switching_model_label(options);
  return "semi-markov:dwell=" + std::string(to_string(model)) +
         ":cap=" + std::to_string(options.dwell_cap) + ":hazard=logistic" +
         (options.emissions == SwitchingEmissions::kKernel ? "/kernel" : "/lmdp");
}

std::vector<AttributionEntry> attribution_entries(const SwitchingResult& result,
                                                  const SwitchingFitOptions& options) {
  std::vector<AttributionEntry> entries;
  entries.push_back({"fit", switching_rule_label(options, result.chosen().model),
                     std::string(to_string(result.chosen().model)), &result, &result.chosen(),
                     result.p_secondary, result.segmentation, true});
  for (const RuleFit& rule : result.rules) {
    entries.push_back({"candidate", switching_rule_label(options, rule.model),
                       std::string(to_string(rule.model)), nullptr, &rule, rule.p_secondary,
                       rule.segmentation, true});
  }
  return entries;
}

Ablations ablation_entries(const SwitchingAnalysis& analysis, const SwitchingResult& result) {
  Ablations ablations;
  const std::vector<double> triggers = {0.8, 1.2, 0.0};
  ablations.fits.reserve(triggers.size());
  for (const double trigger : triggers) {
    SwitchingFitOptions options = analysis.options();
    options.models = {TakeoverModel::kFixed};
    options.trigger_distance = trigger;
    options.refine_thetas = false;
    ablations.fits.push_back(analysis.refit(options));
    const SwitchingResult& fit = ablations.fits.back();
    const std::string label =
        trigger > 0.0 ? switching_model_label(options)
                      : "engaged:dwell=" + std::to_string(options.dwell) + ":trigger=off/kernel";
    ablations.entries.push_back(
        {"ablation", label, "fixed", &fit, &fit.chosen(), fit.p_secondary, fit.segmentation, true});
  }
  // The rule alone: the study's trigger and dwell applied to the positions and obstacles.
  const Trajectory& trajectory = analysis.trajectory();
  Eigen::VectorXd distance(trajectory.size());
  for (int t = 0; t < trajectory.size(); ++t) {
    const auto i = static_cast<std::size_t>(t);
    distance(t) =
        nearest_obstacle_distance(trajectory.transitions[i].position, trajectory.obstacles[i]);
  }
  const SwitchingFitOptions& options = analysis.options();
  const std::vector<bool> labels = rule_labels(distance, options.trigger_distance, options.dwell);
  Eigen::VectorXd hard(trajectory.size());
  for (int t = 0; t < trajectory.size(); ++t) hard(t) = labels[static_cast<std::size_t>(t)];
  ablations.entries.push_back({"baseline",
                               "rule-only:dwell=" + std::to_string(options.dwell) +
                                   ":trigger=" + format_double(options.trigger_distance),
                               "rule-only", nullptr, nullptr, hard, labels, true});
  ablations.entries.push_back(
      {"baseline", "naive", "naive", nullptr, nullptr, result.single_surprise, {}, false});
  return ablations;
}

namespace {

std::string cell_or_na(int value, bool exists) { return exists ? std::to_string(value) : "n/a"; }

// The recorded labels of a run (true = secondary), their share and the row's note.
struct RecordedLabels {
  std::vector<bool> labels;
  double share = std::numeric_limits<double>::quiet_NaN();
  std::string note;
};

RecordedLabels recorded_labels(const Trajectory& trajectory) {
  RecordedLabels recorded;
  for (const Transition& step : trajectory.transitions) {
    recorded.labels.push_back(step.controller == ControllerRole::kSecondary);
  }
  const bool known = trajectory.controllers_known;
  if (known && !recorded.labels.empty()) {
    double secondary = 0.0;
    for (const bool s : recorded.labels) secondary += s ? 1.0 : 0.0;
    recorded.share = secondary / static_cast<double>(recorded.labels.size());
  }
  if (!known) {
    recorded.note = "no recorded labels: scores n/a";
  } else if (onsets(recorded.labels).empty()) {
    recorded.note =
        "no secondary steps recorded: auroc n/a; inferred_share is the false-switch rate";
  }
  return recorded;
}

}  // namespace

void write_attribution_header(std::ostream& out) {
  out << "experiment,ai,set,model,n_steps,true_share,inferred_share,auroc,naive_auroc,f1,"
         "precision,recall,true_onsets,inferred_onsets,onset_error,sigma,primary_alpha,"
         "primary_beta,secondary_alpha,secondary_beta,onset_near,true_sigma,"
         "true_primary_alpha,true_secondary_alpha,labelled_primary_sigma,"
         "labelled_primary_alpha,labelled_secondary_sigma,labelled_secondary_alpha,"
         "naive_sigma,naive_alpha,log_likelihood,naive_log_likelihood,bic,naive_bic,"
         "controllers,dwell,role,rule,brier,takeover_recall,dwell_mean,dwell_sd,dwell_q10,"
         "dwell_q90,hazard_intercept,hazard_slope,note\n";
}

void write_attribution_row(std::ostream& out, const RunLabel& label,
                           const std::optional<RunTruth>& truth, const Trajectory& trajectory,
                           const SwitchingResult& run_fit, const AttributionEntry& entry,
                           const std::vector<EstimateRow>& mle) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t steps = trajectory.transitions.size();
  const RecordedLabels recorded = recorded_labels(trajectory);
  const std::vector<bool>& truth_labels = recorded.labels;
  const bool known = trajectory.controllers_known;
  const bool labelled = !entry.labels.empty();
  const SegmentationScore none{nan, nan, nan, 0, 0, nan, nan, nan};
  const SegmentationScore score =
      known && labelled ? score_segmentation(entry.labels, truth_labels) : none;
  const SegmentationScore inferred =
      labelled ? score_segmentation(entry.labels, entry.labels) : none;
  const double true_share = recorded.share;
  const std::string& note = recorded.note;
  const EstimateRow* primary_mle = mle_of(mle, Subset::kPrimary);
  const EstimateRow* secondary_mle = mle_of(mle, Subset::kSecondary);
  // The run's fit carries the refined thetas and the one-controller comparison; a candidate,
  // ablation or baseline only its own rule.
  const SwitchingResult* fit = entry.result;
  const RuleFit* rule = entry.rule;
  const ControllerFit* primary = fit ? &fit->primary : rule ? &rule->primary : nullptr;
  const ControllerFit* secondary = fit ? &fit->secondary : rule ? &rule->secondary : nullptr;
  const bool fixed = rule && rule->model == TakeoverModel::kFixed;
  const bool learned = rule && !fixed;
  const DwellSummary dwell =
      rule && rule->dwell.size() > 0 ? summarize_dwell(rule->dwell) : DwellSummary{nan, nan, 0, 0};
  const bool has_dwell = rule && rule->dwell.size() > 0;
  const auto field = [&](const ControllerFit* c, double ControllerFit::*member) {
    return na_or(c ? c->*member : nan);
  };
  out << label.experiment << ',' << label.ai << ',' << label.set << ',' << entry.model << ','
      << steps << ',' << na_or(true_share) << ',' << na_or(inferred.predicted_share) << ','
      << na_or(known ? auroc(entry.p, truth_labels) : nan) << ','
      << na_or(known ? auroc(run_fit.single_surprise, truth_labels) : nan) << ',' << na_or(score.f1)
      << ',' << na_or(score.precision) << ',' << na_or(score.recall) << ','
      << (known ? std::to_string(score_segmentation(truth_labels, truth_labels).true_onsets)
                : "n/a")
      << ',' << (labelled ? std::to_string(inferred.true_onsets) : "n/a") << ','
      << na_or(score.onset_error) << ',' << field(primary, &ControllerFit::sigma) << ','
      << field(primary, &ControllerFit::alpha) << ',' << na_or(fit ? fit->primary.beta : nan) << ','
      << field(secondary, &ControllerFit::alpha) << ',' << na_or(fit ? fit->secondary.beta : nan)
      << ',' << na_or(fixed ? rule->chain.onset_near : nan) << ','
      << (truth ? format_double(truth->primary.sigma) : "n/a") << ','
      << (truth ? format_double(truth->primary.alpha) : "n/a") << ','
      << (truth && truth->secondary ? format_double(truth->secondary->alpha) : "n/a") << ','
      << measured_or_na(primary_mle, &EstimateRow::sigma) << ','
      << measured_or_na(primary_mle, &EstimateRow::alpha) << ','
      << measured_or_na(secondary_mle, &EstimateRow::sigma) << ','
      << measured_or_na(secondary_mle, &EstimateRow::alpha) << ',' << na_or(run_fit.single.sigma)
      << ',' << na_or(run_fit.single.alpha) << ','
      << na_or(fit    ? fit->log_likelihood
               : rule ? rule->log_likelihood
                      : nan)
      << ',' << na_or(run_fit.single_log_likelihood) << ','
      << na_or(fit    ? fit->bic
               : rule ? rule->bic
                      : nan)
      << ',' << na_or(run_fit.single_bic) << ',' << (fit ? (fit->prefers_two() ? "2" : "1") : "n/a")
      << ','
      << (fixed && rule->chain.model == DwellModel::kEngaged ? std::to_string(rule->chain.dwell)
                                                             : "n/a")
      << ',' << entry.role << ',' << entry.rule_name << ','
      << na_or(known && entry.probability ? brier_score(entry.p, truth_labels) : nan) << ','
      << na_or(score.takeover_recall) << ',' << na_or(has_dwell ? dwell.mean : nan) << ','
      << na_or(has_dwell ? dwell.sd : nan) << ',' << cell_or_na(dwell.q10, has_dwell) << ','
      << cell_or_na(dwell.q90, has_dwell) << ',' << na_or(learned ? rule->hazard.intercept : nan)
      << ',' << na_or(learned ? rule->hazard.slope : nan) << ',' << note << '\n';
}

void write_attribution_table(std::ostream& out, const RunLabel& label,
                             const std::optional<RunTruth>& truth, const Trajectory& trajectory,
                             const SwitchingResult& result,
                             const std::vector<AttributionEntry>& entries,
                             const std::vector<EstimateRow>& mle, bool header) {
  if (header) write_attribution_header(out);
  for (const AttributionEntry& entry : entries) {
    write_attribution_row(out, label, truth, trajectory, result, entry, mle);
  }
}

void write_switching_steps(std::ostream& out, const Trajectory& trajectory,
                           const SwitchingResult& result) {
  out << "t,controller,p_secondary,inferred\n";
  for (std::size_t t = 0; t < trajectory.transitions.size(); ++t) {
    const Transition& step = trajectory.transitions[t];
    out << step.t << ','
        << (trajectory.controllers_known ? std::string(to_string(step.controller)) : "unknown")
        << ',' << format_significant(result.p_secondary(static_cast<Eigen::Index>(t)), 8) << ','
        << (result.segmentation[t] ? "secondary" : "primary") << '\n';
  }
}

}  // namespace abcirl

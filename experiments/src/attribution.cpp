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

Trajectory relabelled_by_switching(const Trajectory& trajectory, const GridPrior& prior,
                                   FieldEvaluation evaluation, const SwitchingFitOptions& options) {
  class NoPosteriors : public PosteriorSink {
   public:
    void consume(std::size_t, const StepEvidence&, const StepPosterior&, int) override {}
  };
  SwitchingAnalysis switching(trajectory, prior.support(), options);
  std::vector<std::unique_ptr<Scheme>> no_schemes;
  NoPosteriors sink;
  run_inference(trajectory, prior, no_schemes, evaluation, sink, nullptr, &switching);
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

void write_attribution_table(std::ostream& out, const RunLabel& label,
                             const std::optional<RunTruth>& truth, const Trajectory& trajectory,
                             const SwitchingAnalysis& analysis, const SwitchingResult& result,
                             const std::vector<EstimateRow>& mle, bool header) {
  if (header) {
    out << "experiment,ai,set,model,n_steps,true_share,inferred_share,auroc,naive_auroc,f1,"
           "precision,recall,true_onsets,inferred_onsets,onset_error,sigma,primary_alpha,"
           "primary_beta,secondary_alpha,secondary_beta,onset_near,true_sigma,"
           "true_primary_alpha,true_secondary_alpha,labelled_primary_sigma,"
           "labelled_primary_alpha,labelled_secondary_sigma,labelled_secondary_alpha,"
           "naive_sigma,naive_alpha,log_likelihood,naive_log_likelihood,bic,naive_bic,"
           "controllers,dwell,note\n";
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t steps = trajectory.transitions.size();
  std::vector<bool> truth_labels;
  for (const Transition& step : trajectory.transitions) {
    truth_labels.push_back(step.controller == ControllerRole::kSecondary);
  }
  const bool known = trajectory.controllers_known;
  const SegmentationScore score = known ? score_segmentation(result.segmentation, truth_labels)
                                        : SegmentationScore{nan, nan, nan, 0, 0, nan, nan, nan};
  const SegmentationScore inferred = score_segmentation(result.segmentation, result.segmentation);
  double true_share = nan;
  if (known && steps > 0) {
    double secondary = 0.0;
    for (const bool s : truth_labels) secondary += s ? 1.0 : 0.0;
    true_share = secondary / static_cast<double>(steps);
  }
  std::string note;
  if (!known) {
    note = "no recorded labels: scores n/a";
  } else if (score.true_onsets == 0) {
    note = "no secondary steps recorded: auroc n/a; inferred_share is the false-switch rate";
  }
  const EstimateRow* primary_mle = mle_of(mle, Subset::kPrimary);
  const EstimateRow* secondary_mle = mle_of(mle, Subset::kSecondary);
  out << label.experiment << ',' << label.ai << ',' << label.set << ','
      << switching_model_label(analysis.options()) << ',' << steps << ',' << na_or(true_share)
      << ',' << na_or(inferred.predicted_share) << ','
      << na_or(known ? auroc(result.p_secondary, truth_labels) : nan) << ','
      << na_or(known ? auroc(result.single_surprise, truth_labels) : nan) << ',' << na_or(score.f1)
      << ',' << na_or(score.precision) << ',' << na_or(score.recall) << ','
      << (known ? std::to_string(score.true_onsets) : "n/a") << ',' << inferred.true_onsets << ','
      << na_or(score.onset_error) << ',' << na_or(result.primary.sigma) << ','
      << na_or(result.primary.alpha) << ',' << na_or(result.primary.beta) << ','
      << na_or(result.secondary.alpha) << ',' << na_or(result.secondary.beta) << ','
      << na_or(result.chain.onset_near) << ','
      << (truth ? format_double(truth->primary.sigma) : "n/a") << ','
      << (truth ? format_double(truth->primary.alpha) : "n/a") << ','
      << (truth && truth->secondary ? format_double(truth->secondary->alpha) : "n/a") << ','
      << measured_or_na(primary_mle, &EstimateRow::sigma) << ','
      << measured_or_na(primary_mle, &EstimateRow::alpha) << ','
      << measured_or_na(secondary_mle, &EstimateRow::sigma) << ','
      << measured_or_na(secondary_mle, &EstimateRow::alpha) << ',' << na_or(result.single.sigma)
      << ',' << na_or(result.single.alpha) << ',' << na_or(result.log_likelihood) << ','
      << na_or(result.single_log_likelihood) << ',' << na_or(result.bic) << ','
      << na_or(result.single_bic) << ',' << (result.prefers_two() ? 2 : 1) << ','
      << (result.chain.model == DwellModel::kEngaged ? std::to_string(result.chain.dwell) : "n/a")
      << ',' << note << '\n';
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

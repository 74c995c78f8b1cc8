#include "run_pipeline.h"

#include <chrono>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "run_store.h"
#include <abcirl/abc/inference.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/hash.h>
#include <abcirl/core/version.h>
#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/experiments/attribution.h>
#include <abcirl/experiments/calibration_rows.h>
#include <abcirl/experiments/pooled_mle.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void compute_run(const BatchSpec& spec, const RunTask& task, const std::string& batch,
                 const std::vector<std::string>& batch_runs, const fs::path& run_folder) {
  std::vector<TimingRow> timings;
  auto start = std::chrono::steady_clock::now();
  const Trajectory trajectory = task.produce();
  timings.push_back({"n/a", task.seed ? "simulate" : "read", seconds_since(start), 0});
  // The trajectory the methods' tables see: with inferred controllers, its labels are the
  // switching fit's (one extra evidence pass); attribution.csv scores the recorded ones.
  SwitchingFitOptions switching_options;
  switching_options.models = spec.switching.models;
  std::optional<Trajectory> relabelled;
  if (spec.inferred_controllers) {
    start = std::chrono::steady_clock::now();
    relabelled = relabelled_by_switching(trajectory, GridPrior(spec.grid_sigmas, spec.grid_alphas),
                                         spec.evaluation, switching_options);
    timings.push_back({"switching", "relabel", seconds_since(start), 0});
  }
  const Trajectory& analysed = relabelled ? *relabelled : trajectory;

  std::vector<std::unique_ptr<Scheme>> schemes;
  for (const MethodSpec& method : spec.methods) {
    schemes.push_back(SchemeRegistry::instance().create(method));
  }
  AnalysisOptions analysis_options;
  if (task.first_of_group) analysis_options.snapshot_steps = spec.snapshot_steps;
  analysis_options.keep_posteriors = spec.posteriors;
  analysis_options.evaluation = spec.evaluation;
  if (task.truth) {
    analysis_options.true_primary = task.truth->primary;
    analysis_options.true_secondary = task.truth->secondary;
  }
  RunAnalysis analysis(analysed, method_labels(spec.methods), analysis_options);
  const GridPrior prior(spec.grid_sigmas, spec.grid_alphas);
  const UniformPrior box = spec.continuous_prior ? *spec.continuous_prior : prior.hull();
  // Who was in control, inferred without the labels (docs/switching.md).
  SwitchingAnalysis switching(trajectory, prior.support(), switching_options);
  const InferenceCost cost =
      run_inference(analysed, prior, schemes, spec.evaluation, analysis, &box, &switching);
  const SwitchingResult& attribution = switching.finish();
  const std::vector<MethodResults> results = analysis.finish();
  timings.push_back({"n/a", "evidence", cost.evidence_seconds, cost.field_terms});
  for (std::size_t m = 0; m < schemes.size(); ++m) {
    timings.push_back({spec.methods[m].label(), "scheme", cost.scheme_seconds[m], 0});
    timings.push_back({spec.methods[m].label(), "forecast", cost.forecast_seconds[m], 0});
  }
  std::vector<EstimateRow> mle;
  if (spec.pooled_mle) mle = pooled_mle_rows(analysed, schemes, spec.evaluation, timings);
  const std::vector<CalibrationRow> calibration =
      calibration_rows(analysed, task.truth, prior, box, results, schemes, mle,
                       spec.reference_posterior, spec.evaluation, timings);
  for (std::size_t m = 0; m < schemes.size(); ++m) {
    if (const std::optional<RunPosterior> own = schemes[m]->run_posterior()) {
      mle.push_back(estimate_of(results[m].method, *own, analysed.size()));
    }
  }
  timings.push_back({"switching", "switching", switching.seconds(), attribution.lmdp_evaluations});
  std::vector<AttributionEntry> attribution_rows =
      attribution_entries(attribution, switching.options());
  Ablations ablations;
  if (spec.switching.ablations) {
    start = std::chrono::steady_clock::now();
    ablations = ablation_entries(switching, attribution);
    attribution_rows.insert(attribution_rows.end(), ablations.entries.begin(),
                            ablations.entries.end());
    timings.push_back({"switching", "switching-ablations", seconds_since(start), 0});
  }

  StagingFolder staging(run_folder);
  const fs::path& folder = staging.path();
  const RunSummary summary = summarize(analysed, spec.world);
  const auto table = [&](const std::string& name, const auto& write) {
    std::ostringstream text;
    write(text);
    write_text(folder / (name + ".csv"), text.str());
  };
  table("runs",
        [&](std::ostream& out) { write_runs_table(out, task.label, task.truth, summary, true); });
  table("r2", [&](std::ostream& out) { write_r2_table(out, task.label, results, true); });
  table("epsilon", [&](std::ostream& out) { write_epsilon_table(out, task.label, results, true); });
  table("entropy", [&](std::ostream& out) { write_entropy_table(out, task.label, results, true); });
  table("estimates", [&](std::ostream& out) {
    write_estimates_table(out, task.label, task.truth, results, mle, true);
  });
  table("scores", [&](std::ostream& out) {
    write_scores_table(out, task.label, results, analysis.baselines(), true);
  });
  table("snapshots",
        [&](std::ostream& out) { write_snapshots_table(out, task.label, results, true); });
  table("timings", [&](std::ostream& out) { write_timings_table(out, task.label, timings, true); });
  table("calibration",
        [&](std::ostream& out) { write_calibration_table(out, task.label, calibration, true); });
  table("attribution", [&](std::ostream& out) {
    write_attribution_table(out, task.label, task.truth, trajectory, attribution, attribution_rows,
                            mle, true);
  });
  const bool per_step = spec.per_step == PerStepOutput::kAll ||
                        (spec.per_step == PerStepOutput::kFirst && task.first_of_group);
  // Every run keeps its inferred segmentation (P(secondary) and the Viterbi label of each
  // step), whatever --per-step says: it is the switching fit's result, not a diagnostic.
  table("switching",
        [&](std::ostream& out) { write_switching_steps(out, trajectory, attribution); });
  for (const MethodResults& method : results) {
    if (per_step) {
      std::ostringstream text;
      write_steps_table(text, method);
      write_text(folder / "steps" / (method_slug(method.method) + ".csv"), text.str());
    }
    if (spec.posteriors) {
      std::ostringstream text;
      write_posteriors_table(text, method);
      write_text(folder / "posteriors" / (method_slug(method.method) + ".csv"), text.str());
    }
  }
  if (task.seed) {
    // A simulated run stores its trajectory with the initial obstacle state (docs/model.md 1).
    write_trajectory(trajectory,
                     {folder / "trajectory.transitions.csv", folder / "trajectory.obstacles.csv"},
                     "abcirl trajectory of run " + task.id + " (" + spec.name + ")\nversion " +
                         std::string(version()));
  }
  Json sidecar;
  sidecar["kind"] = spec.kind;
  sidecar["experiment"] = spec.name;
  sidecar["run"] = task.id;
  sidecar["seed"] = task.seed ? Json(*task.seed) : Json(nullptr);
  sidecar["steps"] = trajectory.size();
  sidecar["methods"] = method_labels(spec.methods);
  sidecar["config"] = Json::parse(spec.config_json);
  sidecar["output"] = {{"per_step", to_string(spec.per_step)}, {"posteriors", spec.posteriors}};
  sidecar["version"] = std::string(version());
  sidecar["source_fingerprint"] = std::string(source_fingerprint());
  sidecar["build"] = std::string(build_configuration());
  sidecar["batch_fingerprint"] = batch;
  sidecar["fingerprint"] = run_fingerprint(batch, task);
  sidecar["batch_runs"] = batch_runs;
  // What reuse and merge verify before they trust this run (a truncated or emptied table).
  sidecar["files"] = folder_checksums(folder);
  sidecar["timing_rows"] = table_rows(read_file(folder / kWallClockTable));
  write_text(folder / kRunSidecar, sidecar.dump(2) + "\n");  // last: marks the run complete
  staging.commit();
}

}  // namespace abcirl

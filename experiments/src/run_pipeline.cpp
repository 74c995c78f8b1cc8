#include "run_pipeline.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "closed_loop_table.h"
#include "identifiability.h"
#include "run_store.h"
#include <abcirl/abc/inference.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/hash.h>
#include <abcirl/core/version.h>
#include <abcirl/evaluation/run_analysis.h>
#include <abcirl/experiments/attribution.h>
#include <abcirl/experiments/calibration_rows.h>
#include <abcirl/experiments/methods.h>
#include <abcirl/experiments/pooled_mle.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// Newton decrement (nats) to which profile.csv's cells are solved (docs/formats.md).
constexpr double kProfileTolerance = 0.1;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Each method's pooled estimate of the run as a model to run forward (the in-sample closed-loop
// check of `abcirl infer`): the estimate over all steps, or, when the run's labels name a
// secondary controller, the primary's and the secondary's; the `mle` rows carry their betas.
std::vector<ClosedLoopModel> own_models(const Trajectory& trajectory,
                                        const std::vector<MethodResults>& results,
                                        const std::vector<EstimateRow>& estimates) {
  const bool two = trajectory.controllers_known &&
                   std::any_of(trajectory.transitions.begin(), trajectory.transitions.end(),
                               [](const Transition& step) {
                                 return step.controller == ControllerRole::kSecondary;
                               });
  const Subset first = two ? Subset::kPrimary : Subset::kAll;
  std::vector<ClosedLoopModel> models;
  for (const MethodResults& method : results) {
    const auto& primary = method.subsets[static_cast<std::size_t>(first)].pooled;
    const auto& secondary = method.subsets[static_cast<std::size_t>(Subset::kSecondary)].pooled;
    ClosedLoopModel entry{method.method, "own", std::nullopt, ""};
    if (!primary || (two && !secondary)) {
      entry.note = "no pooled grid estimate";
    } else {
      entry.model = FittedModel{{primary->theta, std::nullopt}, std::nullopt, {}};
      if (two) entry.model->secondary = FittedController{secondary->theta, std::nullopt};
    }
    models.push_back(std::move(entry));
  }
  const auto find = [&](Subset subset) -> const EstimateRow* {
    for (const EstimateRow& row : estimates) {
      if (row.method == "mle" && row.subset == subset && row.sigma.exists() && row.alpha.exists() &&
          row.beta.exists()) {
        return &row;
      }
    }
    return nullptr;
  };
  const EstimateRow* primary = find(first);
  const EstimateRow* secondary = two ? find(Subset::kSecondary) : nullptr;
  ClosedLoopModel mle{"mle", "own", std::nullopt, ""};
  if (!primary || (two && !secondary)) {
    mle.note = "no pooled MLE";
  } else {
    mle.model = FittedModel{
        {{primary->sigma.value, primary->alpha.value}, primary->beta.value}, std::nullopt, {}};
    if (two) {
      mle.model->secondary =
          FittedController{{secondary->sigma.value, secondary->alpha.value}, secondary->beta.value};
    }
  }
  const bool fitted = std::any_of(estimates.begin(), estimates.end(),
                                  [](const EstimateRow& row) { return row.method == "mle"; });
  if (fitted) models.push_back(std::move(mle));
  return models;
}

// What the data pin down and the in-sample closed-loop check of a run, when the spec asks for
// them: the profile NLL over the grid (set 1 of each AI) and closed_loop.csv's rows.
struct BehaviourTables {
  std::optional<ProfileGrid> profile;
  std::string closed_loop_rows;
};

BehaviourTables behaviour_tables(const BatchSpec& spec, const RunTask& task,
                                 const Trajectory& analysed,
                                 const std::vector<MethodResults>& results,
                                 const std::vector<EstimateRow>& mle,
                                 std::vector<TimingRow>& timings) {
  BehaviourTables tables;
  if (spec.identifiability && task.first_of_group) {
    const auto start = std::chrono::steady_clock::now();
    LikelihoodOptions options;
    options.field_evaluation = spec.field_evaluation;
    // To 0.1 nats: the report's contours start at 3 nats.
    tables.profile = profile_over_grid(analysed, all_steps(analysed), spec.grid_sigmas,
                                       spec.grid_alphas, options, kProfileTolerance);
    timings.push_back({"n/a", "profile", seconds_since(start), tables.profile->nll_evaluations});
  }
  if (spec.closed_loop_seeds) {
    const auto start = std::chrono::steady_clock::now();
    std::ostringstream rows;
    write_closed_loop_rows(rows, task.label, analysed, own_models(analysed, results, mle),
                           spec.world, *spec.closed_loop_seeds, spec.field_evaluation);
    tables.closed_loop_rows = rows.str();
    timings.push_back({"n/a", "closed-loop", seconds_since(start), 0});
  }
  return tables;
}

// Streams a run's per-step tables (steps/<method>.csv.zst, posteriors/<method>.csv.zst) into its
// staging folder as the steps are computed, zstd-compressed through buffers of a fixed size, so
// that the run keeps none of their rows in memory (docs/performance.md, "Memory").
class StepFiles : public StepSink {
 public:
  StepFiles(const fs::path& folder, const std::vector<MethodSpec>& methods, bool steps,
            bool posteriors) {
    for (const MethodSpec& method : methods) {
      const std::string slug = method_slug(method.label());
      Files files;
      if (steps) files.steps = open(folder / "steps" / (slug + ".csv.zst"));
      if (posteriors) files.posteriors = open(folder / "posteriors" / (slug + ".csv.zst"));
      if (files.steps) write_steps_header(files.steps->text);
      files_.push_back(std::move(files));
    }
  }

  void step(std::size_t method, const StepRecord& record,
            const Eigen::VectorXd& probability) override {
    Files& files = files_.at(method);
    if (files.steps) write_step_row(files.steps->text, record);
    if (files.posteriors) {
      if (record.t == 0) write_posteriors_header(files.posteriors->text, probability.size());
      write_posterior_row(files.posteriors->text, record.t, probability);
    }
  }

  /// Flushes every file; throws the system's reason (a full disk) for one that failed.
  void close() {
    for (Files& files : files_) {
      for (File* file : {files.steps.get(), files.posteriors.get()}) {
        if (file == nullptr) continue;
        file->text.finish();
        file->stream.flush();
        if (!file->stream) throw_file_error("cannot write", file->path.string());
        file->stream.close();
      }
    }
  }

 private:
  struct File {
    fs::path path;
    std::ofstream stream;
    ZstdOutputStream text{stream};  ///< compresses into `stream`
  };
  struct Files {
    std::unique_ptr<File> steps;
    std::unique_ptr<File> posteriors;
  };

  static std::unique_ptr<File> open(const fs::path& path) {
    fs::create_directories(path.parent_path());
    auto file = std::make_unique<File>();
    file->path = path;
    errno = 0;
    file->stream.open(path, std::ios::binary | std::ios::trunc);
    if (!file->stream) throw_file_error("cannot open for writing", path.string());
    return file;
  }

  std::vector<Files> files_;
};

// run.json's text: one key a line, each value compact. Programs read it whole, people key by key
// (`jq . run.json` indents it); indented, the run sidecars took an eighth of the study's results
// (docs/formats.md, "Results of an experiment").
std::string one_key_a_line(const Json& sidecar) {
  std::string text = "{";
  for (const auto& [key, value] : sidecar.items()) {
    text += (text.size() > 1 ? ",\n  " : "\n  ") + Json(key).dump() + ": " + value.dump();
  }
  return text + "\n}\n";
}

// The run's sidecar, written last into `folder`: it marks the run complete and records the
// checksum of every file (docs/formats.md, run.json).
void write_run_sidecar(const fs::path& folder, const BatchSpec& spec, const RunTask& task,
                       const std::string& batch, const std::vector<std::string>& batch_runs,
                       int steps) {
  Json sidecar;
  sidecar["kind"] = spec.kind;
  sidecar["experiment"] = spec.name;
  sidecar["run"] = task.id;
  sidecar["seed"] = task.seed ? Json(*task.seed) : Json(nullptr);
  sidecar["steps"] = steps;
  sidecar["methods"] = method_labels(spec.methods);
  sidecar["method_descriptions"] =
      Json::parse(method_descriptions_json(describe_methods(spec.methods, spec.pooled_mle)));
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
  sidecar["timing_rows"] = table_rows(read_text(folder / kWallClockTable));
  write_text(folder / kRunSidecar, one_key_a_line(sidecar));
}

// "run <id>: ..." for each pooled fit that failed and is written n/a.
std::vector<std::string> failed_fit_warnings(const RunTask& task,
                                             const std::vector<EstimateRow>& mle) {
  std::vector<std::string> warnings;
  for (const EstimateRow& row : mle) {
    if (row.status == "failed") {
      warnings.push_back("run " + task.id + ": the pooled MLE of subset " +
                         std::string(to_string(row.subset)) + " is written n/a: " + row.note);
    }
  }
  return warnings;
}

// What a run's tables are written from.
struct RunTables {
  const RunTask& task;
  RunSummary summary;
  const std::vector<MethodResults>& results;
  const std::vector<ForecastScores>& baselines;
  const std::vector<EstimateRow>& mle;
  const std::vector<TimingRow>& timings;
  const std::vector<CalibrationRow>& calibration;
  const Trajectory& trajectory;  ///< with the recorded labels
  const std::vector<AttributionEntry>& attribution_rows;
  const SwitchingResult& attribution;
  const GridPrior& prior;
  const BehaviourTables& behaviour;
};

// Writes the run's tables (docs/formats.md) into `folder`.
void write_run_tables(const fs::path& folder, const RunTables& run) {
  const RunLabel& label = run.task.label;
  const auto table = [&](const std::string& name, const auto& write) {
    std::ostringstream text;
    write(text);
    const fs::path path = folder / table_file_name(name);
    write_text(path, stored_bytes(path, text.str()));
  };
  table("runs", [&](std::ostream& out) {
    write_runs_table(out, label, run.task.truth, run.summary, true);
  });
  table("r2", [&](std::ostream& out) { write_r2_table(out, label, run.results, true); });
  table("epsilon", [&](std::ostream& out) { write_epsilon_table(out, label, run.results, true); });
  table("entropy", [&](std::ostream& out) { write_entropy_table(out, label, run.results, true); });
  table("estimates", [&](std::ostream& out) {
    write_estimates_table(out, label, run.task.truth, run.results, run.mle, true);
  });
  table("scores", [&](std::ostream& out) {
    write_scores_table(out, label, run.results, run.baselines, true);
  });
  table("snapshots",
        [&](std::ostream& out) { write_snapshots_table(out, label, run.results, true); });
  table("timings", [&](std::ostream& out) { write_timings_table(out, label, run.timings, true); });
  table("closed_loop",
        [&](std::ostream& out) { out << closed_loop_header() << run.behaviour.closed_loop_rows; });
  table("profile",
        [&](std::ostream& out) { write_profile_table(out, label, run.behaviour.profile, true); });
  table("run_posteriors", [&](std::ostream& out) {
    write_run_posteriors_table(out, label, run.prior, run.results,
                               run.behaviour.profile.has_value(), true);
  });
  table("calibration",
        [&](std::ostream& out) { write_calibration_table(out, label, run.calibration, true); });
  table("attribution", [&](std::ostream& out) {
    write_attribution_table(out, label, run.task.truth, run.trajectory, run.attribution,
                            run.attribution_rows, run.mle, true);
  });
  // Every run keeps its inferred segmentation (P(secondary) and the Viterbi label of each
  // step), whatever --per-step says: it is the switching fit's result, not a diagnostic.
  table("switching",
        [&](std::ostream& out) { write_switching_steps(out, run.trajectory, run.attribution); });
}

// The run's metrics, its per-step tables streamed to `step_files`.
AnalysisOptions analysis_options_of(const BatchSpec& spec, const RunTask& task,
                                    StepFiles& step_files) {
  AnalysisOptions options;
  if (task.first_of_group) options.snapshot_steps = spec.snapshot_steps;
  options.keep_steps = false;
  options.step_sink = &step_files;
  options.field_evaluation = spec.field_evaluation;
  if (task.truth) {
    options.true_primary = task.truth->primary;
    options.true_secondary = task.truth->secondary;
  }
  return options;
}

// The run's attribution.csv rows: the switching fit's candidate rules and, when the config asks
// for them, the ablations (timed in `timings`). The ablations' rows point into their fits, which
// the returned value holds: they live until the tables are written.
Ablations attribution_rows_of(const BatchSpec& spec, const SwitchingAnalysis& switching,
                              const SwitchingResult& attribution, std::vector<TimingRow>& timings) {
  Ablations rows;
  rows.entries = attribution_entries(attribution, switching.options());
  if (spec.switching.ablations) {
    const auto start = std::chrono::steady_clock::now();
    Ablations ablations = ablation_entries(switching, attribution);
    // Moving the vector keeps its elements where they are, so the entries stay valid.
    rows.fits = std::move(ablations.fits);
    rows.entries.insert(rows.entries.end(), ablations.entries.begin(), ablations.entries.end());
    timings.push_back({"switching", "switching-ablations", seconds_since(start), 0});
  }
  return rows;
}

// The trajectory the methods' tables see, when it is not the recorded one: with inferred
// controllers, its labels are the switching fit's (one extra evidence pass); attribution.csv
// scores the recorded ones.
std::optional<Trajectory> relabelled_if_asked(const BatchSpec& spec, const Trajectory& trajectory,
                                              const SwitchingFitOptions& options,
                                              std::vector<TimingRow>& timings) {
  if (!spec.inferred_controllers) return std::nullopt;
  const auto start = std::chrono::steady_clock::now();
  std::optional<Trajectory> relabelled = relabelled_by_switching(
      trajectory, GridPrior(spec.grid_sigmas, spec.grid_alphas), spec.field_evaluation, options);
  timings.push_back({"switching", "relabel", seconds_since(start), 0});
  return relabelled;
}

// The evidence's and each method's costs of run_inference(), as timings.csv rows.
void add_inference_timings(const BatchSpec& spec, const InferenceCost& cost,
                           std::vector<TimingRow>& timings) {
  timings.push_back({"n/a", "evidence", cost.evidence_seconds, cost.field_terms});
  for (std::size_t m = 0; m < spec.methods.size(); ++m) {
    timings.push_back({spec.methods[m].label(), "scheme", cost.scheme_seconds[m], 0});
    timings.push_back({spec.methods[m].label(), "forecast", cost.forecast_seconds[m], 0});
  }
}

// What calibration.csv compares for this run. The APF demonstrator's data have an exact
// posterior of their own; the reference's Laplace integral is checked on the first
// kLaplaceCheckedDraws LMDP draws (docs/formats.md).
CalibrationOptions calibration_options_of(const BatchSpec& spec, const RunTask& task) {
  CalibrationOptions options;
  options.reference = spec.reference_posterior;
  options.apf_exact = spec.reference_posterior && task.demonstrator == "apf";
  options.laplace_check = spec.reference_posterior && task.demonstrator == "lmdp" &&
                          task.draw >= 1 && task.draw <= kLaplaceCheckedDraws;
  if (task.beta_prior) {
    options.beta_min = task.beta_prior->first;
    options.beta_max = task.beta_prior->second;
  }
  options.field_evaluation = spec.field_evaluation;
  return options;
}

}  // namespace

std::vector<std::string> compute_run(const BatchSpec& spec, const RunTask& task,
                                     const std::string& batch,
                                     const std::vector<std::string>& batch_runs,
                                     const fs::path& run_folder) {
  // The run's folder is staged from the start: its per-step tables are streamed into it.
  StagingFolder staging(run_folder);
  const fs::path& folder = staging.path();
  std::vector<TimingRow> timings;
  const auto start = std::chrono::steady_clock::now();
  const Trajectory trajectory = task.produce();
  timings.push_back({"n/a", task.seed ? "simulate" : "read", seconds_since(start), 0});
  SwitchingFitOptions switching_options;
  switching_options.models = spec.switching.models;
  const std::optional<Trajectory> relabelled =
      relabelled_if_asked(spec, trajectory, switching_options, timings);
  const Trajectory& analysed = relabelled ? *relabelled : trajectory;

  std::vector<std::unique_ptr<Scheme>> schemes;
  for (const MethodSpec& method : spec.methods) {
    schemes.push_back(SchemeRegistry::instance().create(method));
  }
  if (!spec.pooled_mle) skip_likelihood_subset_fits(schemes);  // no estimates would use them
  const bool per_step = spec.per_step == PerStepOutput::kAll ||
                        (spec.per_step == PerStepOutput::kFirst && task.first_of_group);
  StepFiles step_files(folder, spec.methods, per_step, spec.posteriors);
  RunAnalysis analysis(analysed, method_labels(spec.methods),
                       analysis_options_of(spec, task, step_files));
  const GridPrior prior(spec.grid_sigmas, spec.grid_alphas);
  const UniformPrior box = spec.continuous_prior ? *spec.continuous_prior : prior.hull();
  // Who was in control, inferred without the labels (docs/switching.md).
  SwitchingAnalysis switching(trajectory, prior.support(), switching_options);
  const InferenceCost cost =
      run_inference(analysed, prior, schemes, spec.field_evaluation, analysis, &box, &switching);
  const SwitchingResult& attribution = switching.finish();
  const std::vector<MethodResults> results = analysis.finish();
  step_files.close();
  add_inference_timings(spec, cost, timings);
  std::vector<EstimateRow> mle;
  if (spec.pooled_mle)
    mle = pooled_mle_rows(analysed, schemes, spec.grid_sigmas, spec.field_evaluation, timings);
  const std::vector<std::string> warnings = failed_fit_warnings(task, mle);
  const std::vector<CalibrationRow> calibration =
      calibration_rows(analysed, task.truth, prior, box, results, schemes, mle,
                       calibration_options_of(spec, task), timings);
  for (std::size_t m = 0; m < schemes.size(); ++m) {
    if (const std::optional<RunPosterior> own = schemes[m]->run_posterior()) {
      mle.push_back(estimate_of(results[m].method, *own, analysed.size()));
    }
  }
  timings.push_back({"switching", "switching", switching.seconds(), attribution.lmdp_evaluations});
  const Ablations attribution_rows = attribution_rows_of(spec, switching, attribution, timings);
  const BehaviourTables behaviour = behaviour_tables(spec, task, analysed, results, mle, timings);

  write_run_tables(
      folder, {task, summarize(analysed, spec.world), results, analysis.baselines(), mle, timings,
               calibration, trajectory, attribution_rows.entries, attribution, prior, behaviour});
  if (task.seed) {
    // A simulated run stores its trajectory with the initial obstacle state (docs/model.md 1).
    write_trajectory(
        trajectory,
        {folder / "trajectory.transitions.csv.zst", folder / "trajectory.obstacles.csv.zst"},
        "abcirl trajectory of run " + task.id + " (" + spec.name + ")\nversion " +
            std::string(version()));
  }
  write_run_sidecar(folder, spec, task, batch, batch_runs, trajectory.size());  // last
  staging.commit();
  return warnings;
}

}  // namespace abcirl

#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <abcirl/results/method_description.h>
#include <abcirl/world/trajectory.h>

namespace abcirl {

// The result tables of docs/formats.md as they are read back (the report generator reads
// them; the aggregates and the claims of analysis/ take them as input). Every row keeps the
// experiment, AI, set and (where the table has one) method and subset; a value written "n/a"
// is std::nullopt.

/// A row of runs.csv: the ground truth and its behaviour.
struct RunRecord {
  int ai = 0;
  long long set = 0;
  double sigma = 0.0;
  double alpha = 0.0;
  std::optional<double> secondary_alpha;  ///< none in an experiment without a secondary
  int steps = 0;
  int goals_collected = 0;
  int collisions = 0;
  double primary_share = 0.0;
  /// The checksum of the run's trajectory file (its run.json; "" when absent): runs with equal
  /// checksums in several experiments are one trajectory (docs/model.md 5, "Intervals").
  std::string trajectory_checksum;
};

/// The columns every per-method table (r2, epsilon, entropy, estimates, scores, held_out) has:
/// the run, the method, and the subset of the run's steps with their number.
struct MethodRow {
  int ai = 0;
  long long set = 0;
  std::string method;
  std::string subset;  ///< all, primary or secondary
  int n_steps = 0;
};

/// A row of r2.csv.
struct R2Record : MethodRow {
  std::string predictor;               ///< map, predictive-mode or one-step-ahead
  std::optional<double> r2;            ///< on step vectors (docs/model.md 5)
  std::optional<double> r2_positions;  ///< on absolute positions, for comparison only
};

/// A row of epsilon.csv: the mean over the subset's steps of P_t(eps), eps = 0..180 degrees.
struct EpsilonRecord : MethodRow {
  std::vector<double> probability;  ///< 181 values
};

/// A row of entropy.csv (bits).
struct EntropyRecord : MethodRow {
  double mean = 0.0;
  double median = 0.0;
  double near_max_share = 0.0;
  std::vector<double> histogram;  ///< 72 counts of 0.1-bit bins, h0 = [0, 0.1)
};

/// A row of estimates.csv: a pooled grid cell (ABC, likelihood posterior) or the pooled MLE.
struct EstimateRecord : MethodRow {
  std::optional<double> true_sigma, true_alpha;
  std::optional<double> sigma, alpha, beta, se_sigma, se_alpha, se_log_beta;
  std::optional<double> robust_se_sigma, robust_se_alpha, robust_se_log_beta;
  std::optional<double> hac_se_sigma, hac_se_alpha, hac_se_log_beta, hac_bandwidth;
  std::optional<double> bootstrap_se_sigma, bootstrap_se_alpha, bootstrap_se_log_beta;
  std::optional<double> profile_lower_sigma, profile_upper_sigma;
  std::optional<double> corr_sigma_alpha;  ///< of the observed information (the `mle` fit)
  std::optional<double> nll, profile_gap;
  bool sigma_identified = true;  ///< false where the table says "no"
  std::string status;
  std::optional<long long> evaluations;
};

/// The scores of a method's (or baseline's) forecasts over one subset of a run's steps: means
/// over the steps (docs/model.md 5, docs/formats.md).
struct ForecastScoreRecord : MethodRow {
  std::string temperature_name;       ///< gamma, s or beta; empty where the table says n/a
  std::optional<double> temperature;  ///< median over the steps (scores.csv) or the fit's
  std::optional<double> log_score;    ///< log q_t(h_t), nats
  std::optional<double> crps;         ///< circular CRPS, degrees
  std::optional<double> spread;       ///< E d(H, H'), degrees
  std::optional<double> mode_error;   ///< angle of the forecast's mode to h_t, degrees
  std::vector<int> pit;               ///< PIT histogram counts (20 bins); empty where n/a
};

/// A row of scores.csv: forecasts made along the run itself.
struct ScoreRecord : ForecastScoreRecord {};

/// A row of held_out.csv: a method fitted on other obstacle sets, its forecasts scored on this
/// run. A row that held_out.csv lists under another method's `identical_methods` is read as a
/// copy of that method's row, with `identical_to` naming it.
struct HeldOutRecord : ForecastScoreRecord {
  std::optional<double> sigma, alpha;  ///< the training fit (n/a for baselines and the truth)
  std::string identical_to;            ///< the method that forecasts identically; "" if none
};

/// A row of snapshots.csv: one cell of a stored posterior.
struct SnapshotRecord {
  int ai = 0;
  long long set = 0;
  std::string method;
  int t = 0;
  int cell = 0;
  double sigma = 0.0;
  double alpha = 0.0;
  double probability = 0.0;
};

/// A row of timings.csv (wall-clock: only COSTS.md shows the seconds).
struct TimingRecord {
  int ai = 0;
  long long set = 0;
  std::string method;  ///< "n/a" for phases shared by every method
  std::string phase;
  double seconds = 0.0;
  long long evaluations = 0;
};

/// A row of held_out_closed_loop.csv (or closed_loop.csv): a fitted controller run forward on
/// the run's obstacles, its behaviour averaged over its seeds (docs/formats.md).
struct ClosedLoopRecord {
  int ai = 0;
  long long set = 0;
  std::string method;  ///< "demonstrator" for the observed run itself, "true-theta", a method
  std::string policy;  ///< observed, rl or lmdp
  int seeds = 0;
  int steps = 0;
  std::optional<double> goals_collected;
  std::optional<double> first_goal_steps;  ///< over the seeds that collected a goal
  int first_goal_seeds = 0;
  std::optional<double> collisions;
  std::optional<double> distance_100, distance_500;
};

/// A row of closed_loop_paths.csv: one point of a stored path.
struct PathRecord {
  int ai = 0;
  long long set = 0;
  std::string selection;  ///< typical or worst
  std::string method;
  std::string policy;
  int t = 0;
  double x = 0.0;
  double y = 0.0;
};

/// A row of profile.csv: the profile NLL at one cell (beta profiled out).
struct ProfileRecord {
  int ai = 0;
  long long set = 0;
  double sigma = 0.0;
  double alpha = 0.0;
  double beta = 0.0;
  double nll = 0.0;
};

/// A row of run_posteriors.csv: a method's run-level log posterior at one cell.
struct RunPosteriorRecord {
  int ai = 0;
  long long set = 0;
  std::string method;
  double sigma = 0.0;
  double alpha = 0.0;
  double log_posterior = 0.0;
};

/// One step of a per-step table (runs/<run>/steps/<method>.csv): what Fig. 9 needs.
struct StepEntropy {
  int t = 0;
  double entropy = 0.0;
  bool secondary = false;  ///< made by the secondary controller
};

/// The per-step entropy of one method in the first run of one AI.
struct StepSeries {
  int ai = 0;
  long long set = 0;
  std::string method;
  std::vector<StepEntropy> steps;
};

/// The trajectory of the run whose posteriors snapshots.csv holds (Fig. 2).
struct SnapshotRun {
  int ai = 0;
  long long set = 0;
  Trajectory trajectory;
};

/// One results/<experiment>/ folder.
struct ExperimentResults {
  std::string name;
  std::filesystem::path folder;
  // From experiment.json.
  std::string description;
  std::string version;
  std::string source_fingerprint;
  std::string batch_fingerprint;
  std::string config_fingerprint;  ///< fingerprint() of the sidecar's config, as JSON text
  std::string config_json;         ///< the sidecar's config, indented JSON (sorted keys)
  int max_transitions = 0;
  std::vector<long long> seeds;
  std::string per_step;  ///< which runs have steps/<method>.csv: none, first or all
  std::optional<double> secondary_alpha;  ///< from the config; none without a secondary
  std::string sweep_of;  ///< config key: the experiment whose bandwidth study this is, or ""
  /// Config key: the experiment whose runs these are the first max_transitions steps of.
  std::string prefix_of;
  std::vector<std::string> sidecar_runs;     ///< the run folders experiment.json lists
  std::vector<std::string> sidecar_methods;  ///< the methods experiment.json lists
  /// The typed description of each method experiment.json describes (its methods and `mle`
  /// when the pooled fit ran); empty for results written before sidecars carried them.
  std::vector<MethodDescription> method_descriptions;

  std::vector<std::string> methods;  ///< in order of first appearance in the tables
  std::vector<int> ais;              ///< in order of first appearance in runs.csv
  std::vector<RunRecord> runs;
  std::vector<R2Record> r2;
  std::vector<EpsilonRecord> epsilon;
  std::vector<EntropyRecord> entropy;
  std::vector<EstimateRecord> estimates;
  std::vector<ScoreRecord> scores;
  std::vector<HeldOutRecord> held_out;
  std::vector<SnapshotRecord> snapshots;
  std::vector<TimingRecord> timings;
  std::vector<ClosedLoopRecord> closed_loop;       ///< held_out_closed_loop.csv, when written
  std::vector<PathRecord> closed_loop_paths;       ///< closed_loop_paths.csv, when written
  std::vector<ProfileRecord> profiles;             ///< profile.csv (set 1 of each AI)
  std::vector<RunPosteriorRecord> run_posteriors;  ///< run_posteriors.csv (set 1 of each AI)
  std::vector<StepSeries> step_series;      ///< first run of each AI, every method with steps
  std::optional<SnapshotRun> snapshot_run;  ///< only for the first experiment with snapshots

  bool has_secondary() const { return secondary_alpha.has_value(); }
  /// The description of the method labelled `method`; nullptr for a baseline or an
  /// undescribed method.
  const MethodDescription* describe(const std::string& method) const {
    return find_method(method_descriptions, method);
  }
};

/// Everything the report reads.
struct ResultSet {
  std::filesystem::path root;
  std::vector<ExperimentResults> experiments;  ///< in natural order of folder names
  /// Kernel-bandwidth studies (configs with `sweep_of`), shown only in their own section.
  std::vector<ExperimentResults> sweeps;
  /// Experiments cut at a shorter N (configs with `prefix_of`), shown only in their section.
  std::vector<ExperimentResults> prefixes;
  std::vector<std::string> methods;  ///< union, in order of first appearance
  /// The union of the experiments', sweeps' and prefixes' method descriptions, by label.
  std::vector<MethodDescription> method_descriptions;
  std::vector<int> ais;                      ///< union, in order of first appearance
  std::vector<std::string> ignored_folders;  ///< results folders of another kind (infer)
  /// fingerprint() of every file read except timings.csv (paths relative to `root`, then the
  /// content), so a reader can tell whether two reports come from the same tables.
  std::string input_fingerprint;
  /// What the reader noticed but did not refuse (a table abcirl wrote without rows, such as
  /// held_out.csv of AIs with one run each), for the report to print.
  std::vector<std::string> warnings;

  const MethodDescription* describe(const std::string& method) const {
    return find_method(method_descriptions, method);
  }
};

}  // namespace abcirl

#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <abcirl/abc/prior.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/controllers/study_grid.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/switching/switching_fit.h>
#include <abcirl/world/simulation.h>

namespace abcirl {

/// The secondary controller of Experiments 2 to 4 (docs/model.md 3).
struct SecondaryConfig {
  double alpha = 1.0;  ///< the secondary's alpha; its sigma is the primary's
  /// The takeover rule (key "rule"); with TakeoverRule::kHazard, `switching.seed` is the
  /// config's "seed", and each run draws from a generator seeded by (seed, AI, set).
  SwitchingOptions switching;
};

/// How the switching fit runs (key "switching", docs/switching.md).
struct SwitchingConfig {
  /// The takeover rules fitted, BIC choosing among them (key "models"): the fixed rule alone
  /// by default, as the study's rule is part of its design (docs/model.md 3).
  std::vector<TakeoverModel> models = {TakeoverModel::kFixed};
  /// Also score the baselines and ablations of the report (key "ablations"): more rows in
  /// attribution.csv, a few more fits a run.
  bool ablations = false;
  bool is_default() const { return models == SwitchingConfig{}.models && !ablations; }
};

/// Truths drawn from a continuous uniform prior instead of a list of AIs (key "theta_sample"):
/// `count` draws of (sigma, alpha), each on obstacle set obstacle_sets[k mod n].
struct ThetaSample {
  double sigma_low = kStudySigmaLow;  ///< the study grid's box (study_grid.h)
  double sigma_high = kStudySigmaHigh;
  double alpha_low = 0.0;
  double alpha_high = 1.0;
  int count = 100;
  std::uint64_t seed = 1;  ///< of the std::mt19937_64 the draws come from (UniformPrior::sample)
};

/// Who produces an experiment's runs (key "demonstrators").
struct Demonstrator {
  /// "apf" (the study's controller), "lmdp" (the LMDP policy, docs/model.md 6) or "rl" (the
  /// deterministic RL controller of docs/model.md 3 at the truth: the model every method fits).
  std::string kind = "apf";
  double beta = 1000.0;    ///< the LMDP policy's inverse temperature (lmdp only)
  std::uint64_t seed = 1;  ///< the LMDP policy's draws: seeded by (seed, draw, set) (lmdp only)
  /// Instead of `beta`: each run's beta drawn log-uniformly from [low, high], the prior the
  /// reference posterior then integrates over (lmdp only).
  std::optional<std::pair<double, double>> beta_prior;
  std::optional<int> count;  ///< runs only the first `count` truths (all when empty)
};

/// An experiment as its config file describes it (experiments/configs/*.json; every key is
/// documented in experiments/configs/README.md).
struct ExperimentConfig {
  std::string name;
  std::string description;
  /// Key "kind", the results' kind (docs/formats.md): "experiment" (the default: the study's
  /// runs, read by the report's study sections), "switching" (a stochastic takeover rule),
  /// "sensitivity" (another grid or demonstrator) or "calibration" (a theta sample).
  std::string kind = "experiment";
  std::vector<FieldParameters> ais;         ///< ground-truth primary controllers, AI 1..n
  std::optional<ThetaSample> theta_sample;  ///< instead of `ais`: truths drawn from a prior
  std::vector<Demonstrator> demonstrators{Demonstrator{}};  ///< each runs every truth
  /// Axes of the grid prior of the discrete schemes (key "grid"; default the study's,
  /// docs/model.md 4).
  std::vector<double> grid_sigmas;
  std::vector<double> grid_alphas;
  /// Compute the exact LMDP posterior of every single-controller run for calibration.csv
  /// (key "reference_posterior"; costly).
  bool reference_posterior = false;
  std::vector<std::uint64_t> obstacle_sets;  ///< seeds of the obstacle sets
  WorldOptions world;                        ///< max_transitions = N
  std::optional<SecondaryConfig> secondary;
  SwitchingConfig switching;
  std::vector<MethodSpec> methods;  ///< parsed and validated once, in table order
  bool pooled_mle = true;           ///< fit the pooled likelihood MLE per subset
  std::string field_evaluation = "fast";
  std::set<int> snapshot_steps;  ///< t of full posteriors kept for set 1 of each AI
  /// Name of the experiment whose kernel-bandwidth study this is (configs/sweep*.json), or
  /// empty: the report shows such a batch only in its bandwidth section.
  std::string sweep_of;
  /// Name of the experiment whose runs this one's are the first max_transitions steps of
  /// (configs/prefix*.json, key "prefix_of"), or empty: the report shows such a batch only in
  /// its section on the run length N.
  std::string prefix_of;
  /// Key "closed_loop": {"seeds": K}: the held-out closed-loop check of held_out_closed_loop.csv,
  /// with K seeds for each LMDP policy (0: the RL controllers only); empty: no check.
  std::optional<int> closed_loop_seeds;
  /// Key "identifiability": the profile NLL over (sigma, alpha) and every method's run-level
  /// posterior of set 1 of each AI (profile.csv, run_posteriors.csv).
  bool identifiability = false;

  /// Canonical JSON text of the whole configuration (defaults filled in): what result
  /// sidecars record and what the cache fingerprint hashes.
  std::string canonical_json() const;
  /// The truths: `ais`, or the theta sample's draws.
  std::vector<FieldParameters> truths() const;
  /// The continuous prior of sampling schemes and of calibration: the theta sample's, else the
  /// grid's hull (GridPrior::hull).
  UniformPrior continuous_prior() const;
  /// True when the runs are the study's (`ais`, the APF demonstrator alone).
  bool is_study_layout() const;
};

/// Parses and validates a config. Throws InputError naming the file, the key path (for
/// example "ais[1].alpha"), the bad value and what was expected, for: a missing file, bad JSON
/// (with line and column), an unknown key, a wrong type, alpha outside [0, 1], sigma <= 0,
/// N <= 0, an empty list, a non-finite number, an unknown method.
ExperimentConfig parse_experiment_config(const std::string& text, const std::string& source);
ExperimentConfig read_experiment_config(const std::filesystem::path& path);

}  // namespace abcirl

#pragma once

#include <abcirl/abc/scheme.h>
#include <abcirl/controllers/fields.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/world/simulation.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace abcirl {

/// The secondary controller of Experiments 2 and 3 (SPEC.md 3).
struct SecondaryConfig {
  double alpha = 1.0;  ///< the secondary's alpha; its sigma is the primary's
  SwitchingOptions switching;
};

/// An experiment as its config file describes it (experiments/configs/*.json; every key is
/// documented in experiments/configs/README.md).
struct ExperimentConfig {
  std::string name;
  std::string description;
  std::vector<FieldParameters> ais;          ///< ground-truth primary controllers, AI 1..n
  std::vector<std::uint64_t> obstacle_sets;  ///< seeds of the obstacle sets
  WorldOptions world;                        ///< max_transitions = N
  std::optional<SecondaryConfig> secondary;
  std::vector<MethodSpec> methods;  ///< parsed and validated once, in table order
  bool pooled_mle = true;           ///< fit the pooled likelihood MLE per subset
  std::string field_evaluation = "fast";
  std::set<int> snapshot_steps;      ///< t of full posteriors kept for set 1 of each AI

  /// Canonical JSON text of the whole configuration (defaults filled in): what result
  /// sidecars record and what the cache fingerprint hashes.
  std::string canonical_json() const;
};

/// Parses and validates a config. Throws InputError naming the file, the key path (for
/// example "ais[1].alpha"), the bad value and what was expected, for: a missing file, bad JSON
/// (with line and column), an unknown key, a wrong type, alpha outside [0, 1], sigma <= 0,
/// N <= 0, an empty list, a non-finite number, an unknown method.
ExperimentConfig parse_experiment_config(const std::string& text, const std::string& source);
ExperimentConfig read_experiment_config(const std::filesystem::path& path);

}  // namespace abcirl

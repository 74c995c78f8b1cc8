#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>

#include <abcirl/abc/scheme.h>
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/rl_controller.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/hash.h>
#include <abcirl/core/path_name.h>
#include <abcirl/core/random.h>
#include <abcirl/experiments/commands.h>
#include <abcirl/experiments/methods.h>
#include <abcirl/likelihood/lmdp_policy.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

std::string run_id(std::size_t ai, std::uint64_t set) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "ai%zu-set%02llu", ai, static_cast<unsigned long long>(set));
  return buffer;
}

// `value` in decimal with at least `width` digits.
std::string padded(std::uint64_t value, int width) {
  std::string text = std::to_string(value);
  if (static_cast<int>(text.size()) < width) {
    text.insert(0, static_cast<std::size_t>(width) - text.size(), '0');
  }
  return text;
}

}  // namespace

std::vector<RunTask> experiment_tasks(const ExperimentConfig& config) {
  std::vector<RunTask> tasks;
  const std::vector<FieldParameters> truths = config.truths();
  const bool study = config.is_study_layout();
  for (const Demonstrator& demonstrator : config.demonstrators) {
    const std::size_t count =
        demonstrator.count ? static_cast<std::size_t>(*demonstrator.count) : truths.size();
    for (std::size_t a = 0; a < count; ++a) {
      const FieldParameters primary = truths[a];
      std::optional<FieldParameters> secondary;
      if (config.secondary) secondary = FieldParameters{primary.sigma, config.secondary->alpha};
      // A theta sample puts draw k on one obstacle set, cycling through the list; AIs run on
      // every set.
      std::vector<std::uint64_t> sets = config.obstacle_sets;
      if (config.theta_sample) sets = {config.obstacle_sets[a % config.obstacle_sets.size()]};
      for (std::size_t s = 0; s < sets.size(); ++s) {
        const std::uint64_t seed = sets[s];
        RunTask task;
        // The study's runs keep their names; other layouts name the demonstrator and the
        // draw: "lmdp-draw007-set02" (docs/formats.md).
        const std::string truth_name =
            config.theta_sample ? "draw" + padded(a + 1, 3) : "ai" + std::to_string(a + 1);
        task.id = study ? run_id(a + 1, seed)
                        : demonstrator.kind + "-" + truth_name + "-set" + padded(seed, 2);
        task.label = {
            config.name,
            study ? std::to_string(a + 1) : demonstrator.kind + "-" + std::to_string(a + 1),
            std::to_string(seed)};
        task.truth = RunTruth{primary, secondary};
        task.seed = seed;
        if (config.theta_sample) {
          task.demonstrator = demonstrator.kind;
          task.draw = static_cast<int>(a + 1);
          task.beta_prior = demonstrator.beta_prior;
        }
        task.first_of_group = s == 0 && (!config.theta_sample || a == 0);
        const WorldOptions world = config.world;
        const std::optional<SecondaryConfig> switching = config.secondary;
        const Demonstrator who = demonstrator;
        const std::uint64_t draw = a;
        task.produce = [world, seed, primary, switching, who, draw] {
          const ObstacleSet obstacles = generate_obstacle_set(seed, world.obstacles);
          std::unique_ptr<Policy> policy;
          if (who.kind == "lmdp") {
            // std::seed_seq's mixing is specified by the standard: portable.
            std::seed_seq mix{who.seed, draw, seed};
            std::mt19937_64 generator(mix);
            double beta = who.beta;
            if (who.beta_prior) {  // log-uniform, the reference posterior's prior of beta
              const double low = std::log(who.beta_prior->first);
              const double high = std::log(who.beta_prior->second);
              beta = std::exp(low + (high - low) * portable_uniform(generator));
            }
            policy = std::make_unique<LmdpPolicy>(primary, beta, generator());
          } else if (who.kind == "rl") {
            policy = std::make_unique<RlController>(primary);
          } else if (switching) {
            SwitchingOptions rule = switching->switching;
            if (rule.rule == TakeoverRule::kHazard) {
              // Each run its own takeover draws, seeded by (seed, AI, set) through
              // std::seed_seq, whose mixing the standard specifies (docs/model.md 3).
              std::seed_seq mix{rule.seed, draw, seed};
              std::mt19937_64 generator(mix);
              rule.seed = generator();
            }
            policy = std::make_unique<SwitchingController>(
                primary, FieldParameters{primary.sigma, switching->alpha}, rule);
          } else {
            policy = std::make_unique<ApfController>(primary);
          }
          return simulate(world, obstacles, *policy);
        };
        tasks.push_back(std::move(task));
      }
    }
  }
  return tasks;
}

BatchReport run_experiment(const ExperimentConfig& config, const std::filesystem::path& out,
                           const OutputRequest& output, const ExecutionOptions& execution) {
  BatchSpec spec;
  // The config says its kind (docs/formats.md): the report's study sections read folders of
  // kind "experiment" only, its switching section those of kind "switching", its calibration
  // section those of kinds "calibration" and "sensitivity".
  spec.kind = config.kind;
  spec.name = config.name;
  spec.config_json = config.canonical_json();
  spec.methods = config.methods;
  spec.pooled_mle = config.pooled_mle;
  spec.switching = config.switching;
  spec.field_evaluation = parse_field_evaluation(config.field_evaluation);
  spec.snapshot_steps = config.snapshot_steps;
  spec.world = config.world;
  spec.grid_sigmas = config.grid_sigmas;
  spec.grid_alphas = config.grid_alphas;
  spec.continuous_prior = config.continuous_prior();
  spec.reference_posterior = config.reference_posterior;
  spec.identifiability = config.identifiability;
  spec.per_step = output.per_step;
  spec.posteriors = output.posteriors;
  return execute_batch(spec, experiment_tasks(config), out / config.name, execution);
}

namespace {

constexpr std::string_view kTransitionsSuffix = ".transitions.csv";

// The run name of a trajectory file: "<name>" of "<name>.transitions.csv" (else the file's
// stem), checked as every name that becomes a folder (docs/formats.md, Names).
std::string trajectory_name(const std::filesystem::path& transitions) {
  std::string name = transitions.filename().string();
  if (name.ends_with(kTransitionsSuffix)) {
    name.resize(name.size() - kTransitionsSuffix.size());
  } else {
    name = transitions.stem().string();
  }
  // "..transitions.csv" would name runs/. itself, ".transitions.csv" nothing at all.
  require_path_name(name, transitions.string(), "trajectory name");
  return name;
}

}  // namespace

std::filesystem::path obstacles_beside(const std::filesystem::path& transitions) {
  if (!transitions.filename().string().ends_with(kTransitionsSuffix)) {
    throw InputError(transitions.string() +
                     ": expected a name ending in '.transitions.csv' (or give --obstacles)");
  }
  return transitions.parent_path() / (trajectory_name(transitions) + ".obstacles.csv");
}

BatchReport infer_trajectories(const std::vector<TrajectoryFiles>& inputs,
                               const InferRequest& request, const std::filesystem::path& out,
                               const OutputRequest& output, const ExecutionOptions& execution) {
  register_all_methods();
  if (inputs.empty()) throw InputError("infer: no trajectory given");
  if (const std::optional<std::string> problem = path_name_problem(request.name)) {
    throw UsageError("--name = '" + request.name + "': " + *problem);
  }
  BatchSpec spec;
  spec.kind = "infer";
  spec.name = request.name;
  const std::vector<std::string> requested =
      request.methods.empty() ? SchemeRegistry::instance().default_methods() : request.methods;
  for (const std::string& method : requested) {
    try {
      spec.methods.push_back(SchemeRegistry::instance().parse(method, "--method"));
    } catch (const InputError& error) {
      throw UsageError(error.what());  // a flag value: exit 2 as every other flag
    }
  }
  if (const auto twice = first_duplicate(method_labels(spec.methods))) {
    throw UsageError("--method = '" + requested[twice->second] + "': the method " +
                     spec.methods[twice->second].label() + " again (as --method '" +
                     requested[twice->first] + "'): expected each method once");
  }
  spec.pooled_mle = request.pooled_mle;
  spec.field_evaluation = request.field_evaluation;
  spec.per_step = output.per_step;
  spec.posteriors = output.posteriors;
  spec.inferred_controllers = request.inferred_controllers;
  if (request.closed_loop) spec.closed_loop_seeds = request.closed_loop_seeds;

  std::vector<RunTask> tasks;
  nlohmann::json inputs_json = nlohmann::json::array();
  for (const TrajectoryFiles& files : inputs) {
    auto trajectory =
        std::make_shared<const Trajectory>(read_trajectory(files, {}, request.checks));
    RunTask task;
    const std::string stem = trajectory_name(files.transitions);
    for (const RunTask& other : tasks) {
      if (other.id == stem)
        throw InputError(files.transitions.string() + ": a second trajectory named '" + stem + "'");
    }
    task.id = stem;
    task.label = {request.name, "n/a", stem};
    task.input_fingerprint =
        fingerprint(read_text(files.transitions) + "\n" + read_text(files.obstacles));
    task.produce = [trajectory] { return *trajectory; };
    inputs_json.push_back({{"name", stem}, {"fingerprint", task.input_fingerprint}});
    tasks.push_back(std::move(task));
  }
  nlohmann::json config;
  config["name"] = request.name;
  config["methods"] = method_labels(spec.methods);
  config["pooled_mle"] = spec.pooled_mle;
  config["field_evaluation"] =
      request.field_evaluation == FieldEvaluation::kFast ? "fast" : "reference";
  config["inputs"] = inputs_json;
  config["controllers"] = request.inferred_controllers ? "inferred" : "recorded";
  config["closed_loop"] =
      request.closed_loop ? nlohmann::json{{"seeds", request.closed_loop_seeds}} : nlohmann::json();
  spec.config_json = config.dump(2);
  return execute_batch(spec, tasks, out, execution);
}

}  // namespace abcirl

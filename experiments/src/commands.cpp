#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include <abcirl/abc/scheme.h>
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/hash.h>
#include <abcirl/experiments/commands.h>
#include <abcirl/experiments/methods.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

std::string run_id(std::size_t ai, std::uint64_t set) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "ai%zu-set%02llu", ai, static_cast<unsigned long long>(set));
  return buffer;
}

}  // namespace

std::vector<RunTask> experiment_tasks(const ExperimentConfig& config) {
  std::vector<RunTask> tasks;
  for (std::size_t a = 0; a < config.ais.size(); ++a) {
    const FieldParameters primary = config.ais[a];
    std::optional<FieldParameters> secondary;
    if (config.secondary) secondary = FieldParameters{primary.sigma, config.secondary->alpha};
    for (std::size_t s = 0; s < config.obstacle_sets.size(); ++s) {
      const std::uint64_t seed = config.obstacle_sets[s];
      RunTask task;
      task.id = run_id(a + 1, seed);
      task.label = {config.name, std::to_string(a + 1), std::to_string(seed)};
      task.truth = RunTruth{primary, secondary};
      task.seed = seed;
      task.first_of_group = s == 0;
      const WorldOptions world = config.world;
      const std::optional<SecondaryConfig> switching = config.secondary;
      task.produce = [world, seed, primary, switching] {
        const ObstacleSet obstacles = generate_obstacle_set(seed, world.obstacles);
        std::unique_ptr<Policy> policy;
        if (switching) {
          policy = std::make_unique<SwitchingController>(
              primary, FieldParameters{primary.sigma, switching->alpha}, switching->switching);
        } else {
          policy = std::make_unique<ApfController>(primary);
        }
        return simulate(world, obstacles, *policy);
      };
      tasks.push_back(std::move(task));
    }
  }
  return tasks;
}

BatchReport run_experiment(const ExperimentConfig& config, const std::filesystem::path& out,
                           const OutputRequest& output, const ExecutionOptions& execution) {
  BatchSpec spec;
  spec.kind = "experiment";
  spec.name = config.name;
  spec.config_json = config.canonical_json();
  spec.methods = config.methods;
  spec.pooled_mle = config.pooled_mle;
  spec.evaluation = parse_field_evaluation(config.field_evaluation);
  spec.snapshot_steps = config.snapshot_steps;
  spec.world = config.world;
  spec.per_step = output.per_step;
  spec.posteriors = output.posteriors;
  return execute_batch(spec, experiment_tasks(config), out / config.name, execution);
}

std::filesystem::path obstacles_beside(const std::filesystem::path& transitions) {
  const std::string name = transitions.filename().string();
  const std::string suffix = ".transitions.csv";
  if (name.size() <= suffix.size() ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    throw InputError(transitions.string() +
                     ": expected a name ending in '.transitions.csv' (or give --obstacles)");
  }
  return transitions.parent_path() /
         (name.substr(0, name.size() - suffix.size()) + ".obstacles.csv");
}

BatchReport infer_trajectories(const std::vector<TrajectoryFiles>& inputs,
                               const InferRequest& request, const std::filesystem::path& out,
                               const OutputRequest& output, const ExecutionOptions& execution) {
  register_all_methods();
  if (inputs.empty()) throw InputError("infer: no trajectory given");
  BatchSpec spec;
  spec.kind = "infer";
  spec.name = request.name;
  const std::vector<std::string> requested =
      request.methods.empty() ? SchemeRegistry::instance().default_methods() : request.methods;
  for (const std::string& method : requested) {
    spec.methods.push_back(SchemeRegistry::instance().parse(method, "--method"));
  }
  spec.pooled_mle = request.pooled_mle;
  spec.evaluation = request.evaluation;
  spec.per_step = output.per_step;
  spec.posteriors = output.posteriors;

  std::vector<RunTask> tasks;
  nlohmann::json inputs_json = nlohmann::json::array();
  for (const TrajectoryFiles& files : inputs) {
    auto trajectory =
        std::make_shared<const Trajectory>(read_trajectory(files, {}, request.checks));
    RunTask task;
    std::string stem = files.transitions.filename().string();
    const std::string suffix = ".transitions.csv";
    if (stem.size() > suffix.size() && stem.ends_with(suffix)) {
      stem.resize(stem.size() - suffix.size());
    } else {
      stem = files.transitions.stem().string();
    }
    for (const RunTask& other : tasks) {
      if (other.id == stem)
        throw InputError(files.transitions.string() + ": a second trajectory named '" + stem + "'");
    }
    task.id = stem;
    task.label = {request.name, "n/a", stem};
    task.input_fingerprint =
        fingerprint(read_file(files.transitions) + "\n" + read_file(files.obstacles));
    task.produce = [trajectory] { return *trajectory; };
    inputs_json.push_back({{"name", stem}, {"fingerprint", task.input_fingerprint}});
    tasks.push_back(std::move(task));
  }
  nlohmann::json config;
  config["name"] = request.name;
  config["methods"] = method_labels(spec.methods);
  config["pooled_mle"] = spec.pooled_mle;
  config["field_evaluation"] = request.evaluation == FieldEvaluation::kFast ? "fast" : "reference";
  config["inputs"] = inputs_json;
  spec.config_json = config.dump(2);
  return execute_batch(spec, tasks, out, execution);
}

}  // namespace abcirl

// abcirl: the command-line entry point (README.md, "Running one experiment" and "Running the
// methods on your own trajectories"; exit codes in core/error.h and README.md).
#include <cstdio>
#include <iostream>
#include <optional>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <abcirl/abc/kernel.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/core/command_line.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/core/path_name.h>
#include <abcirl/core/version.h>
#include <abcirl/experiments/commands.h>
#include <abcirl/experiments/methods.h>
#include <abcirl/results/experiment_table.h>

namespace abcirl {
namespace {

// An empty --out would name the working directory's "runs/" and tables, or none at all.
const CLI::Validator kNotEmpty(
    [](const std::string& path) {
      return path.empty() ? std::string("an empty path: expected a folder") : std::string();
    },
    "PATH");

// A trajectory file that exists, plain or as its compressed form beside it (docs/formats.md,
// "Compressed tables").
const CLI::Validator kExistingTable(
    [](const std::string& path) {
      return std::filesystem::is_regular_file(abcirl::stored_file(path))
                 ? std::string()
                 : "File does not exist: " + path;
    },
    "FILE");

struct CommonFlags {
  int threads = 1;
  std::string shard = "1/1";
  std::string per_step;
  bool posteriors = false;
  bool quiet = false;
  bool replace = false;
};

void add_common_flags(CLI::App& command, CommonFlags& flags, const std::string& per_step_default) {
  flags.per_step = per_step_default;
  command.add_option("--threads,-j", flags.threads, "Runs computed in parallel")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  command.add_option("--shard", flags.shard, "Compute only slice K of N of the runs (K/N)")
      ->capture_default_str();
  command
      .add_option("--per-step", flags.per_step,
                  "Per-step tables for: none, first (set 1 of each AI), all")
      ->capture_default_str();
  command.add_flag("--posteriors", flags.posteriors,
                   "Also write every step's full posterior (large; docs/formats.md)");
  command.add_flag("--quiet,-q", flags.quiet, "No progress display");
  command.add_flag("--replace", flags.replace,
                   "Write into a results folder that holds another batch's results (another "
                   "experiment name or kind, or other runs), replacing them once the new ones "
                   "are complete (never a file abcirl did not write)");
}

ExecutionOptions execution_of(const CommonFlags& flags) {
  ExecutionOptions options;
  options.threads = flags.threads;
  options.shard = parse_shard(flags.shard);
  options.progress = !flags.quiet && ::isatty(STDERR_FILENO) != 0;
  options.replace = flags.replace;
  return options;
}

OutputRequest output_of(const CommonFlags& flags) {
  return {parse_per_step(flags.per_step), flags.posteriors};
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& warning : warnings) std::cerr << "abcirl: warning: " << warning << '\n';
}

void print_report(const std::string& what, const BatchReport& report,
                  const std::filesystem::path& out) {
  print_warnings(report.warnings);
  std::cerr << what << ": " << report.computed << " runs computed, " << report.reused << " reused";
  if (report.other_shards > 0) std::cerr << ", " << report.other_shards << " left to other shards";
  std::cerr << (report.assembled ? "; tables in " : "; run folders in ") << out.string() << '\n';
}

// `abcirl run`: experiment configs to simulate and infer on.
struct RunCommand {
  CLI::App* app = nullptr;
  CommonFlags flags;
  std::vector<std::string> configs;
  std::string out = "results";
};

void add_run_command(CLI::App& app, RunCommand& command) {
  command.app = app.add_subcommand("run", "Simulate an experiment and run every method on it");
  command.app
      ->add_option("configs", command.configs,
                   "Experiment config files (experiments/configs/*.json)")
      ->required()
      ->check(CLI::ExistingFile);
  command.app
      ->add_option("--out,-o", command.out, "Results root; each experiment goes to <out>/<name>/")
      ->check(kNotEmpty)
      ->capture_default_str();
  add_common_flags(*command.app, command.flags, "first");
}

void execute_run(const RunCommand& command) {
  const ExecutionOptions execution = execution_of(command.flags);
  const OutputRequest output = output_of(command.flags);
  // Every config is validated before anything runs, so a bad one writes nothing.
  std::vector<ExperimentConfig> parsed;
  for (const std::string& path : command.configs) parsed.push_back(read_experiment_config(path));
  // Two configs of one name would write one folder, the second replacing the first.
  for (std::size_t k = 1; k < parsed.size(); ++k) {
    for (std::size_t j = 0; j < k; ++j) {
      if (parsed[j].name == parsed[k].name) {
        throw InputError(command.configs[k] + ": 'name' = \"" + parsed[k].name + "\", as in " +
                         command.configs[j] +
                         ": expected each config of one run to have its own "
                         "name (it names the results folder)");
      }
    }
  }
  for (const ExperimentConfig& config : parsed) {
    const BatchReport report = run_experiment(config, command.out, output, execution);
    print_report(config.name, report, std::filesystem::path(command.out) / config.name);
  }
}

// `abcirl infer`: a user's recorded trajectories.
struct InferCommand {
  CLI::App* app = nullptr;
  CommonFlags flags;
  std::vector<std::string> transitions;
  std::string obstacles;
  std::string out;
  InferRequest request;
  bool no_mle = false;
  bool no_closed_loop = false;
  std::string evaluation = "fast";
};

void add_infer_command(CLI::App& app, InferCommand& command) {
  CLI::App* infer = app.add_subcommand(
      "infer", "Run methods on recorded trajectories (docs/formats.md, Trajectories)");
  command.app = infer;
  InferRequest& request = command.request;
  infer
      ->add_option("transitions", command.transitions,
                   "<name>.transitions.csv files (plain, or stored as .csv.zst)")
      ->required()
      ->check(kExistingTable);
  infer->add_option("--obstacles", command.obstacles,
                    "Obstacles file (default: <name>.obstacles.csv beside each input)");
  infer->add_option("--out,-o", command.out, "Results folder")->required()->check(kNotEmpty);
  infer->add_option("--method,-m", request.methods,
                    "Method, e.g. grid/exponential:gamma=10 (repeatable; default: all)");
  infer->add_option("--name", request.name, "Value of the experiment column")
      ->check(CLI::Validator(
          [](const std::string& name) {
            const std::optional<std::string> problem = path_name_problem(name);
            return problem ? "'" + name + "': " + *problem : std::string();
          },
          "NAME"))
      ->capture_default_str();
  infer->add_flag("--no-mle", command.no_mle, "Skip the pooled likelihood MLE");
  infer
      ->add_option("--closed-loop-seeds", request.closed_loop_seeds,
                   "Seeds of each LMDP policy in the closed-loop check (closed_loop.csv; 0: the "
                   "RL controllers only)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  infer->add_flag("--no-closed-loop", command.no_closed_loop,
                  "Skip the closed-loop check (fitted controllers run forward, closed_loop.csv)");
  infer->add_flag("--inferred-controllers", request.inferred_controllers,
                  "Per-controller tables on the labels the switching fit infers "
                  "(docs/switching.md)");
  infer->add_option("--field-evaluation", command.evaluation, "fast or reference")
      ->check(CLI::IsMember({"fast", "reference"}))
      ->capture_default_str();
  infer
      ->add_option("--max-track-positions", request.checks.max_track_positions,
                   "Refuse an initial-state obstacles file whose obstacles x steps exceed this")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_common_flags(*infer, command.flags, "all");
}

void execute_infer(const InferCommand& command) {
  if (!command.obstacles.empty() && command.transitions.size() != 1) {
    throw UsageError("--obstacles = '" + command.obstacles +
                     "': only with a single transitions file");
  }
  std::vector<TrajectoryFiles> inputs;
  for (const std::string& path : command.transitions) {
    inputs.push_back({path, command.obstacles.empty() ? obstacles_beside(path)
                                                      : std::filesystem::path(command.obstacles)});
  }
  InferRequest request = command.request;
  request.pooled_mle = !command.no_mle;
  request.closed_loop = !command.no_closed_loop;
  request.field_evaluation = parse_field_evaluation(command.evaluation);
  const BatchReport report = infer_trajectories(
      inputs, request, command.out, output_of(command.flags), execution_of(command.flags));
  print_report("infer", report, command.out);
}

// `abcirl merge`: shard results folders into one.
struct MergeCommand {
  CLI::App* app = nullptr;
  std::vector<std::string> sources;
  std::string out;
  bool replace = false;
};

void add_merge_command(CLI::App& app, MergeCommand& command) {
  command.app = app.add_subcommand("merge", "Combine shard results into one results folder");
  command.app->add_option("sources", command.sources, "Results folders of the shards")->required();
  command.app->add_option("--out,-o", command.out, "Merged results folder")
      ->required()
      ->check(kNotEmpty);
  command.app->add_flag("--replace", command.replace,
                        "Write into a results folder that holds another batch's results, "
                        "replacing them once the merged ones are complete");
}

void execute_merge(const MergeCommand& command) {
  std::vector<std::filesystem::path> paths(command.sources.begin(), command.sources.end());
  print_warnings(merge_results(paths, command.out, command.replace));
  std::cerr << "merged " << command.sources.size() << " folders into " << command.out << '\n';
}

// A table or run name: a plain name (core/path_name.h), never a path out of the folder.
const CLI::Validator kPlainName(
    [](const std::string& name) { return path_name_problem(name).value_or(std::string()); },
    "NAME");

// `abcirl table`: one table of a results folder as CSV on standard output, for other tools.
struct TableCommand {
  CLI::App* app = nullptr;
  std::string folder;
  std::string table;
  std::optional<std::string> run;
};

void add_table_command(CLI::App& app, TableCommand& command) {
  command.app = app.add_subcommand(
      "table", "Print one table of an experiment's results as CSV (docs/formats.md)");
  command.app->add_option("folder", command.folder, "An experiment's results folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  command.app->add_option("table", command.table, "The table's name: r2, scores, held_out, ...")
      ->required()
      ->check(kPlainName);
  command.app
      ->add_option("--run", command.run,
                   "Only this run folder's table (e.g. ai1-set01); default: every run's")
      ->check(kPlainName);
}

void execute_table(const TableCommand& command) {
  // Read whole before anything is printed: a table that fails verification prints nothing.
  const std::string text = experiment_table_text(command.folder, command.table, command.run);
  std::cout << text << std::flush;
  if (!std::cout) throw UsageError("standard output: cannot write the table");
}

// `abcirl methods`: what the registries hold.
void print_methods() {
  std::cout << "schemes:\n";
  for (const std::string& name : SchemeRegistry::instance().names()) {
    std::cout << "  " << name << "  " << SchemeRegistry::instance().summary(name) << '\n';
  }
  std::cout << "kernels:\n";
  for (const std::string& name : KernelRegistry::instance().names()) {
    std::cout << "  " << name << "  " << KernelRegistry::instance().summary(name) << '\n';
  }
  std::cout << "default methods:\n";
  for (const std::string& method : SchemeRegistry::instance().default_methods()) {
    std::cout << "  " << method << '\n';
  }
}

int run_main(int argc, char** argv) {
  CLI::App app{"abcirl: ABC and likelihood inverse reinforcement learning of collision avoidance"};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       std::string(version()) + " (" + std::string(build_configuration()) + ")");
  RunCommand run;
  add_run_command(app, run);
  InferCommand infer;
  add_infer_command(app, infer);
  MergeCommand merge;
  add_merge_command(app, merge);
  TableCommand table;
  add_table_command(app, table);
  CLI::App* methods = app.add_subcommand("methods", "List the registered schemes and kernels");

  if (const std::optional<int> code = parse_command_line(app, argc, argv)) return *code;

  install_interrupt_handlers();
  register_all_methods();
  if (*run.app) {
    execute_run(run);
  } else if (*infer.app) {
    execute_infer(infer);
  } else if (*merge.app) {
    execute_merge(merge);
  } else if (*table.app) {
    execute_table(table);
  } else if (*methods) {
    print_methods();
  }
  return static_cast<int>(ExitCode::kSuccess);
}

}  // namespace
}  // namespace abcirl

int main(int argc, char** argv) {
  return abcirl::run_command("abcirl", [&] { return abcirl::run_main(argc, argv); });
}

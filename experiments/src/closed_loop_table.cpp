#include "closed_loop_table.h"

#include <algorithm>
#include <map>
#include <sstream>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/format.h>
#include <abcirl/core/parallel.h>
#include <abcirl/evaluation/held_out.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// Steps between two points of a stored path: a 2000-step path in 401 points is far finer than
// a figure's pixels.
constexpr int kPathStride = 5;

std::string number_or_na(const std::optional<double>& value) {
  return value ? format_double(*value) : std::string("n/a");
}

// The model without its betas: the RL controllers at its thetas.
FittedModel deterministic(FittedModel model) {
  model.primary.beta.reset();
  if (model.secondary) model.secondary->beta.reset();
  return model;
}

// A model's LMDP version exists when every controller has a beta.
bool has_lmdp(const FittedModel& model) {
  return model.primary.beta && (!model.secondary || model.secondary->beta);
}

std::string model_key(const FittedModel& model) {
  std::string key;
  const auto add = [&](const FittedController& controller) {
    key += format_double(controller.theta.sigma) + ',' + format_double(controller.theta.alpha) +
           ',' + (controller.beta ? format_double(*controller.beta) : "rl") + ';';
  };
  add(model.primary);
  if (model.secondary) add(*model.secondary);
  return key;
}

void write_model_columns(std::ostream& out, const FittedModel& model) {
  const auto controller = [&](const std::optional<FittedController>& c) {
    if (!c) {
      out << "n/a,n/a,n/a,";
      return;
    }
    out << format_double(c->theta.sigma) << ',' << format_double(c->theta.alpha) << ','
        << number_or_na(c->beta) << ',';
  };
  controller(model.primary);
  controller(model.secondary);
}

void write_result_columns(std::ostream& out, int steps, const ClosedLoopResult& result) {
  out << steps << ',' << format_double(result.goals_collected) << ','
      << number_or_na(result.first_goal_steps) << ',' << result.first_goal_seeds << ','
      << format_double(result.collisions) << ',' << number_or_na(result.distance_100) << ','
      << number_or_na(result.distance_500) << ",\n";
}

void write_label(std::ostream& out, const RunLabel& label, const std::string& method,
                 const std::string& policy, int seeds, const std::string& train_sets) {
  out << label.experiment << ',' << label.ai << ',' << label.set << ',' << csv_field(method) << ','
      << policy << ',' << seeds << ',' << train_sets << ',';
}

// Runs models forward once each, however many rows share one (grid methods often agree).
class ClosedLoopCache {
 public:
  ClosedLoopCache(const Trajectory& observed, const WorldOptions& world, int seeds,
                  FieldEvaluation field_evaluation)
      : observed_(observed), world_(world), seeds_(seeds), field_evaluation_(field_evaluation) {}

  const ClosedLoopResult& result(const FittedModel& model) {
    const std::string key = model_key(model);
    auto found = results_.find(key);
    if (found == results_.end()) {
      found =
          results_.emplace(key, closed_loop(observed_, model, world_, seeds_, 1, field_evaluation_))
              .first;
    }
    return found->second;
  }

 private:
  const Trajectory& observed_;
  const WorldOptions& world_;
  int seeds_;
  FieldEvaluation field_evaluation_;
  std::map<std::string, ClosedLoopResult> results_;
};

// The demonstrator's own behaviour: the row every model is compared with.
void write_observed_row(std::ostream& out, const RunLabel& label, const Trajectory& trajectory,
                        const WorldOptions& world) {
  const Behaviour own = behaviour_of(trajectory, world);
  write_label(out, label, "demonstrator", "observed", 1, "none");
  out << "n/a,n/a,n/a,n/a,n/a,n/a,";
  ClosedLoopResult result;
  result.seeds = 1;
  result.goals_collected = own.goals_collected;
  if (own.first_goal_steps) result.first_goal_steps = *own.first_goal_steps;
  result.first_goal_seeds = own.first_goal_steps ? 1 : 0;
  result.collisions = own.collisions;
  if (trajectory.size() >= kShortWindow) result.distance_100 = 0.0;
  if (trajectory.size() >= kLongWindow) result.distance_500 = 0.0;
  write_result_columns(out, own.steps, result);
}

// The rows of one model: its RL controllers, then its LMDP policy when it has betas.
void write_model_rows(std::ostream& out, const RunLabel& label, const ClosedLoopModel& entry,
                      ClosedLoopCache& cache, int steps, int seeds) {
  if (!entry.model) {
    write_label(out, label, entry.method, "rl", 0, entry.train_sets);
    out << "n/a,n/a,n/a,n/a,n/a,n/a," << steps << ",n/a,n/a,0,n/a,n/a,n/a," << csv_field(entry.note)
        << '\n';
    return;
  }
  std::vector<FittedModel> variants{deterministic(*entry.model)};
  if (has_lmdp(*entry.model) && seeds > 0) variants.push_back(*entry.model);
  for (const FittedModel& model : variants) {
    const ClosedLoopResult& result = cache.result(model);
    write_label(out, label, entry.method, model.stochastic() ? "lmdp" : "rl", result.seeds,
                entry.train_sets);
    write_model_columns(out, model);
    write_result_columns(out, steps, result);
  }
}

}  // namespace

std::string closed_loop_header() {
  return "experiment,ai,set,method,policy,seeds,train_sets,sigma,alpha,beta,secondary_sigma,"
         "secondary_alpha,secondary_beta,steps,goals_collected,first_goal_steps,first_goal_seeds,"
         "collisions,distance_100,distance_500,note\n";
}

void write_closed_loop_rows(std::ostream& out, const RunLabel& label, const Trajectory& trajectory,
                            const std::vector<ClosedLoopModel>& models, const WorldOptions& world,
                            int seeds, FieldEvaluation field_evaluation) {
  ClosedLoopCache cache(trajectory, world, seeds, field_evaluation);
  write_observed_row(out, label, trajectory, world);
  for (const ClosedLoopModel& model : models) {
    write_model_rows(out, label, model, cache, trajectory.size(), seeds);
  }
}

namespace {

// One test run of the held-out check.
struct TestRun {
  const HeldOutSplit* split = nullptr;
  HeldOutRun run;
  std::string rows;
  std::optional<double> ranking_distance;  ///< mle's (else the truth's) RL distance_500 (or _100)
  std::vector<ClosedLoopModel> models;
};

std::optional<double> optional_number(const CsvRow& row, std::size_t column) {
  if (row.text(column) == "n/a") return std::nullopt;
  return row.number(column);
}

const HeldOutFit* find_fit(const HeldOutSplit& split, const std::string& method, Subset subset) {
  for (const HeldOutFit& fit : split.fits) {
    if (fit.method == method && fit.subset == subset) return &fit;
  }
  return nullptr;
}

// The truth and every method's fit as models of the test run: the primary from the `all`
// steps' fit, or, for a run with a secondary controller, from the primary's steps and the
// secondary from the secondary's.
std::vector<ClosedLoopModel> test_models(const HeldOutSplit& split, const FittedModel& truth,
                                         const SwitchingOptions& switching) {
  std::vector<ClosedLoopModel> models{{"true-theta", "none", truth, ""}};
  std::vector<std::string> methods;
  for (const HeldOutFit& fit : split.fits) {
    if (std::find(methods.begin(), methods.end(), fit.method) == methods.end()) {
      methods.push_back(fit.method);
    }
  }
  for (const std::string& method : methods) {
    const bool two = truth.secondary.has_value();
    const HeldOutFit* primary = find_fit(split, method, two ? Subset::kPrimary : Subset::kAll);
    const HeldOutFit* secondary = two ? find_fit(split, method, Subset::kSecondary) : nullptr;
    ClosedLoopModel entry{method, primary ? primary->train_sets : "none", std::nullopt, ""};
    if (!primary || !primary->theta || (two && (!secondary || !secondary->theta))) {
      entry.note = "no estimate on the training runs";
    } else {
      FittedModel model{{*primary->theta, primary->beta}, std::nullopt, switching};
      if (two) model.secondary = FittedController{*secondary->theta, secondary->beta};
      entry.model = model;
    }
    models.push_back(std::move(entry));
  }
  return models;
}

void compute_test_run(const fs::path& run_root, TestRun& test, const SwitchingOptions& switching,
                      int seeds, FieldEvaluation field_evaluation) {
  const fs::path folder = run_root / test.run.id;
  const Trajectory trajectory =
      read_trajectory({folder / "trajectory.transitions.csv", folder / "trajectory.obstacles.csv"});
  const CsvTable runs = CsvTable::read(folder / "runs.csv");
  const CsvRow& row = runs.rows().front();
  FittedModel truth{
      {{row.number(runs.column("sigma")), row.number(runs.column("alpha"))}, std::nullopt},
      std::nullopt,
      switching};
  if (const std::optional<double> alpha = optional_number(row, runs.column("secondary_alpha"))) {
    truth.secondary = FittedController{{truth.primary.theta.sigma, *alpha}, std::nullopt};
  }
  test.models = test_models(*test.split, truth, switching);
  const WorldOptions world;
  const RunLabel label{test.run.experiment, test.run.ai, test.run.set};
  ClosedLoopCache cache(trajectory, world, seeds, field_evaluation);
  std::ostringstream out;
  write_observed_row(out, label, trajectory, world);
  for (const ClosedLoopModel& model : test.models) {
    write_model_rows(out, label, model, cache, trajectory.size(), seeds);
  }
  test.rows = out.str();
  for (const std::string method : {"mle", "true-theta"}) {
    for (const ClosedLoopModel& entry : test.models) {
      if (entry.method != method || !entry.model || test.ranking_distance) continue;
      // Over 500 steps, or 100 for a shorter run.
      const ClosedLoopResult& result = cache.result(deterministic(*entry.model));
      test.ranking_distance = result.distance_500 ? result.distance_500 : result.distance_100;
    }
  }
}

void write_path(std::ostream& out, const TestRun& test, const std::string& selection,
                const std::string& method, const std::string& policy, const Trajectory& path) {
  const std::string prefix = test.run.experiment + ',' + test.run.ai + ',' + test.run.set + ',' +
                             selection + ',' + csv_field(method) + ',' + policy + ',';
  if (path.transitions.empty()) return;
  const Vec2& start = path.transitions.front().position;
  out << prefix << "0," << format_double(start.x()) << ',' << format_double(start.y()) << '\n';
  for (int k = 0; k < path.size(); ++k) {
    if ((k + 1) % kPathStride != 0 && k + 1 != path.size()) continue;
    const Vec2& p = path.transitions[static_cast<std::size_t>(k)].next_position;
    out << prefix << k + 1 << ',' << format_double(p.x()) << ',' << format_double(p.y()) << '\n';
  }
}

// The paths of one selected test run: the demonstrator's, each model's RL path and the first
// seed of each LMDP policy.
void write_paths(std::ostream& out, const fs::path& run_root, const TestRun& test,
                 const std::string& selection, int seeds, FieldEvaluation field_evaluation) {
  const fs::path folder = run_root / test.run.id;
  const Trajectory observed =
      read_trajectory({folder / "trajectory.transitions.csv", folder / "trajectory.obstacles.csv"});
  const WorldOptions world;
  write_path(out, test, selection, "demonstrator", "observed", observed);
  for (const ClosedLoopModel& entry : test.models) {
    if (!entry.model) continue;
    std::vector<FittedModel> variants{deterministic(*entry.model)};
    if (has_lmdp(*entry.model) && seeds > 0) variants.push_back(*entry.model);
    for (const FittedModel& model : variants) {
      write_path(out, test, selection, entry.method, model.stochastic() ? "lmdp" : "rl",
                 run_forward(observed, model, world, 1, field_evaluation));
    }
  }
}

SwitchingOptions switching_of(const Json& config) {
  SwitchingOptions options;
  if (config.is_object() && config.contains("secondary") && config.at("secondary").is_object()) {
    const Json& secondary = config.at("secondary");
    if (secondary.contains("trigger_distance")) {
      options.trigger_distance = secondary.at("trigger_distance").get<double>();
    }
    if (secondary.contains("engaged_steps")) {
      options.engaged_steps = secondary.at("engaged_steps").get<int>();
    }
  }
  return options;
}

}  // namespace

ClosedLoopTables held_out_closed_loop_tables(const fs::path& out,
                                             const std::vector<std::string>& runs,
                                             const nlohmann::json& config, int seeds,
                                             FieldEvaluation field_evaluation, int threads) {
  const fs::path run_root = out / "runs";
  const std::vector<HeldOutSplit> splits = held_out_splits(out, runs);
  const SwitchingOptions switching = switching_of(config);
  std::vector<TestRun> tests;
  for (const HeldOutSplit& split : splits) {
    for (const HeldOutRun& run : split.test) tests.push_back({&split, run, "", std::nullopt, {}});
  }
  for_each_in_parallel(tests.size(), threads, [&](std::size_t k) {
    compute_test_run(run_root, tests[k], switching, seeds, field_evaluation);
  });

  std::ostringstream table;
  table << closed_loop_header();
  for (const TestRun& test : tests) table << test.rows;
  // The typical (median) and the worst test run by the distance of the fitted path.
  std::vector<const TestRun*> ranked;
  for (const TestRun& test : tests) {
    if (test.ranking_distance) ranked.push_back(&test);
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const TestRun* a, const TestRun* b) {
    return *a->ranking_distance < *b->ranking_distance;
  });
  std::ostringstream paths;
  paths << "experiment,ai,set,selection,method,policy,t,x,y\n";
  if (!ranked.empty()) {
    write_paths(paths, run_root, *ranked[(ranked.size() - 1) / 2], "typical", seeds,
                field_evaluation);
    write_paths(paths, run_root, *ranked.back(), "worst", seeds, field_evaluation);
  }
  return {table.str(), paths.str()};
}

}  // namespace abcirl

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <abcirl/abc/kernel.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/rl_controller.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/format.h>
#include <abcirl/core/parallel.h>
#include <abcirl/evaluation/held_out.h>
#include <abcirl/evaluation/scores.h>
#include <abcirl/evaluation/tables.h>
#include <abcirl/likelihood/lmdp_likelihood.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;

struct RunInfo {
  std::string id;
  std::string experiment;
  std::string ai;
  std::string set;
  std::optional<FieldParameters> primary;    ///< the truth (runs.csv)
  std::optional<FieldParameters> secondary;  ///< with the secondary's alpha
};

// How a fitted method forecasts a test step (docs/model.md 5, "Held out").
enum class Forecast {
  kKernel,  // the RL heading of theta through the method's kernel at its temperature
  kPolicy,  // the LMDP policy at theta and beta
  kApf,     // the APF heading at the truth through the exponential kernel
  kCopied,  // a baseline that fits nothing: its scores.csv row on the test run
};

struct Fit {
  std::string method;
  Subset subset = Subset::kAll;
  Forecast kind = Forecast::kKernel;
  bool truth = false;  // theta is the run's truth (the oracle's and true controller's)
  std::optional<FieldParameters> theta;
  std::string temperature_name;
  std::optional<double> temperature;
  std::unique_ptr<Kernel> kernel;
  std::optional<KernelProfile> profile;
  std::string note;
  std::vector<std::string> identical;  // methods that forecast exactly as this one
  std::string key;                     // equal keys: identical forecasts
};

std::optional<double> optional_number(const CsvRow& row, std::size_t column) {
  if (row.text(column) == "n/a") return std::nullopt;
  return row.number(column);
}

Subset subset_of(const CsvRow& row, std::size_t column) {
  for (const Subset subset : kSubsets) {
    if (row.text(column) == to_string(subset)) return subset;
  }
  row.fail(column, "all, primary or secondary");
}

std::string scheme_name(const std::string& method) {
  return method.substr(0, method.find_first_of(":/"));
}

// Per (method, subset): the training runs' pooled estimates and forecast temperatures.
struct TrainingValues {
  std::vector<double> sigma, alpha, beta, temperature;
  std::string temperature_name;
};
using TrainingTable = std::map<std::pair<std::string, int>, TrainingValues>;

void read_training(const fs::path& folder, TrainingTable& values,
                   std::vector<std::pair<std::string, int>>& order) {
  const auto key_of = [&](const std::string& method, Subset subset) {
    const auto key = std::make_pair(method, static_cast<int>(subset));
    if (!values.count(key)) order.push_back(key);
    return key;
  };
  const CsvTable estimates = CsvTable::read(folder / "estimates.csv");
  const std::size_t e_method = estimates.column("method"), e_subset = estimates.column("subset");
  for (const CsvRow& row : estimates.rows()) {
    TrainingValues& v = values[key_of(row.text(e_method), subset_of(row, e_subset))];
    const auto s = optional_number(row, estimates.column("sigma"));
    const auto a = optional_number(row, estimates.column("alpha"));
    const auto b = optional_number(row, estimates.column("beta"));
    if (s && a) {
      v.sigma.push_back(*s);
      v.alpha.push_back(*a);
    }
    if (b) v.beta.push_back(*b);
  }
  const CsvTable scores = CsvTable::read(folder / "scores.csv");
  const std::size_t method = scores.column("method"), subset = scores.column("subset"),
                    name = scores.column("temperature_name"),
                    temperature = scores.column("temperature");
  for (const CsvRow& row : scores.rows()) {
    TrainingValues& v = values[key_of(row.text(method), subset_of(row, subset))];
    if (const auto t = optional_number(row, temperature)) {
      v.temperature.push_back(*t);
      v.temperature_name = row.text(name);
    }
  }
}

// The fit of one (method, subset) on the training runs, or a note why there is none.
Fit make_fit(const std::string& method, Subset subset, const TrainingValues& v) {
  Fit fit;
  fit.method = method;
  fit.subset = subset;
  const std::string scheme = scheme_name(method);
  if (method == "uniform-heading" || method == "prior-predictive") {
    fit.kind = Forecast::kCopied;
    return fit;
  }
  fit.temperature = median_or_none(v.temperature);
  fit.temperature_name = v.temperature_name;
  if (method == "oracle-plug-in" || method == "true-controller") {
    fit.kind = method == "oracle-plug-in" ? Forecast::kPolicy : Forecast::kApf;
    fit.truth = true;
    if (!fit.temperature) fit.note = "no temperature on the training runs";
    return fit;
  }
  if (!v.sigma.empty()) fit.theta = FieldParameters{median(v.sigma), median(v.alpha)};
  if (!fit.theta) fit.note = "no estimate on the training runs";
  if (method == "mle") {
    fit.kind = Forecast::kPolicy;
    fit.temperature_name = "beta";
    fit.temperature = median_or_none(v.beta);
  } else if (scheme == "likelihood") {
    fit.kind = Forecast::kPolicy;
  } else if (scheme == "fitted-exponential") {
    fit.kind = Forecast::kKernel;
    if (fit.temperature) fit.profile = KernelProfile::exponential(*fit.temperature);
  } else if (const std::size_t slash = method.find('/'); slash != std::string::npos) {
    // A kernel scheme: its kernel, at the training runs' median scale when it takes one.
    register_builtin_methods();
    fit.kind = Forecast::kKernel;
    fit.kernel = KernelRegistry::instance().create(method.substr(slash + 1), method);
    const bool scaled = fit.temperature_name == "s";
    if (scaled && !fit.temperature) fit.note = "no kernel scale on the training runs";
    fit.profile =
        KernelProfile::of(*fit.kernel, scaled && fit.temperature ? *fit.temperature : 0.0);
    if (!scaled) {
      fit.temperature = fit.kernel->temperature(0.0).known()
                            ? std::optional<double>(fit.kernel->temperature(0.0).value)
                            : std::nullopt;
      fit.temperature_name = std::string(fit.kernel->temperature(0.0).name);
    }
  } else {
    fit.note = "no held-out forecast for this scheme";
  }
  if (fit.kind == Forecast::kPolicy && fit.note.empty() && !fit.temperature) {
    fit.note = "no beta on the training runs";
  }
  if ((fit.kind == Forecast::kPolicy || fit.kind == Forecast::kKernel) && fit.note.empty() &&
      fit.temperature == std::nullopt && !fit.profile) {
    fit.note = "no temperature on the training runs";
  }
  return fit;
}

std::string forecast_key(const Fit& fit) {
  if (!fit.note.empty() || fit.kind == Forecast::kCopied) return "";
  std::vector<std::string> parts = {std::to_string(static_cast<int>(fit.kind)),
                                    std::to_string(static_cast<int>(fit.subset)),
                                    fit.truth ? "truth" : "fit"};
  if (fit.theta) {
    parts.push_back(format_double(fit.theta->sigma));
    parts.push_back(format_double(fit.theta->alpha));
  }
  if (fit.temperature) parts.push_back(fit.temperature_name + format_double(*fit.temperature));
  if (fit.kind == Forecast::kKernel && fit.profile) {
    // Two kernels forecast alike only when their profiles are equal at every offset.
    for (int offset = 0; offset <= kMaxHeadingOffset; ++offset) {
      parts.push_back(format_double(fit.profile->log_probability(offset)));
    }
  }
  std::string key;
  for (const std::string& part : parts) {
    key += part;
    key += '|';
  }
  return key;
}

// Methods whose forecasts are identical by construction (the same kind, theta and profile)
// are kept once: the first, listing the others.
std::vector<Fit> merge_identical(std::vector<Fit> fits) {
  std::vector<Fit> kept;
  for (Fit& fit : fits) {
    fit.key = forecast_key(fit);
    const auto same = std::find_if(kept.begin(), kept.end(), [&](const Fit& other) {
      return !fit.key.empty() && other.key == fit.key;
    });
    if (same != kept.end()) {
      same->identical.push_back(fit.method);
    } else {
      kept.push_back(std::move(fit));
    }
  }
  return kept;
}

std::vector<Fit> fit_on(const fs::path& run_root, const std::vector<RunInfo>& train) {
  TrainingTable values;
  std::vector<std::pair<std::string, int>> order;
  for (const RunInfo& run : train) read_training(run_root / run.id, values, order);
  std::vector<Fit> fits;
  for (const auto& key : order) {
    fits.push_back(make_fit(key.first, static_cast<Subset>(key.second), values.at(key)));
  }
  return merge_identical(std::move(fits));
}

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string text;
  for (const std::string& part : parts) {
    if (!text.empty()) text += separator;
    text += part;
  }
  return text;
}

}  // namespace
namespace {

// The heading forecast of one fit at one test step.
class HeldOutForecaster {
 public:
  HeldOutForecaster(const std::vector<Fit>& fits, const RunInfo& run,
                    FieldEvaluation field_evaluation)
      : fits_(fits), run_(run) {
    for (const Fit& fit : fits_) {
      if (!fit.note.empty() || fit.kind == Forecast::kCopied) continue;
      for (const ControllerRole role : {ControllerRole::kPrimary, ControllerRole::kSecondary}) {
        if (const std::optional<FieldParameters> theta = theta_of(fit, role)) column(theta->sigma);
      }
    }
    evaluator_ = std::make_unique<BoundaryFieldEvaluator>(sigmas_, field_evaluation);
    mixtures_.resize(fits_.size());
    for (std::size_t f = 0; f < fits_.size(); ++f) {
      if (fits_[f].kind == Forecast::kApf && fits_[f].temperature) {
        apf_profiles_.emplace(f, KernelProfile::exponential(*fits_[f].temperature));
      }
    }
  }

  std::optional<FieldParameters> theta_of(const Fit& fit, ControllerRole role) const {
    if (!fit.truth) return fit.theta;
    return role == ControllerRole::kSecondary && run_.secondary ? run_.secondary : run_.primary;
  }

  void evaluate(const Transition& step, const Points& obstacles) {
    evaluator_->evaluate(step.position, obstacles, step.goal, fields_);
    step_ = &step;
    obstacles_ = &obstacles;
  }

  // False when the fit cannot forecast this step (no truth for an oracle).
  bool forecast(std::size_t f, HeadingForecast& out) {
    const Fit& fit = fits_[f];
    const std::optional<FieldParameters> theta = theta_of(fit, step_->controller);
    if (!theta) return false;
    const Eigen::Ref<const Eigen::VectorXd> repulsive = fields_.repulsive.col(column(theta->sigma));
    if (fit.kind == Forecast::kPolicy) {
      lmdp_log_policy(repulsive, fields_.attractive, lmdp_weights(theta->alpha, *fit.temperature),
                      log_policy_);
      std::array<double, kHeadingCount> log_masses{};
      for (int b = 0; b < kHeadingCount; ++b)
        log_masses[static_cast<std::size_t>(b)] = log_policy_(b);
      out.set_log_masses(log_masses);
      return true;
    }
    const int heading = fit.kind == Forecast::kApf
                            ? apf_heading(step_->position, *obstacles_, step_->goal, *theta)
                            : rl_heading(repulsive, fields_.attractive, theta->alpha);
    const KernelProfile& profile = fit.kind == Forecast::kApf ? apf_profiles_.at(f) : *fit.profile;
    const int headings[1] = {heading};
    mixtures_[f].forecast(Eigen::VectorXd::Zero(1), headings, profile, out);
    return true;
  }

 private:
  Eigen::Index column(double sigma) {
    const auto found = std::find(sigmas_.begin(), sigmas_.end(), sigma);
    if (found == sigmas_.end()) sigmas_.push_back(sigma);
    return static_cast<Eigen::Index>(std::find(sigmas_.begin(), sigmas_.end(), sigma) -
                                     sigmas_.begin());
  }

  const std::vector<Fit>& fits_;
  const RunInfo& run_;
  std::vector<double> sigmas_;
  std::unique_ptr<BoundaryFieldEvaluator> evaluator_;
  BoundaryFields fields_;
  Eigen::VectorXd log_policy_;
  std::vector<KernelMixtureForecaster> mixtures_;
  std::map<std::size_t, KernelProfile> apf_profiles_;
  const Transition* step_ = nullptr;
  const Points* obstacles_ = nullptr;
};

void write_prefix(std::ostream& out, const RunInfo& run, const Fit& fit, int n,
                  const std::string& train_sets) {
  out << run.experiment << ',' << run.ai << ',' << run.set << ',' << fit.method << ','
      << (fit.identical.empty() ? "none" : join(fit.identical, ";")) << ',' << to_string(fit.subset)
      << ',' << n << ',' << train_sets << ','
      << (fit.theta && !fit.truth ? format_double(fit.theta->sigma) : "n/a") << ','
      << (fit.theta && !fit.truth ? format_double(fit.theta->alpha) : "n/a") << ','
      << (fit.temperature ? fit.temperature_name : "n/a") << ','
      << (fit.temperature ? format_double(*fit.temperature) : "n/a") << ',';
}

std::string na_scores() {
  std::string text = "n/a,n/a,n/a,n/a";
  for (int b = 0; b < kPitBins; ++b) text += ",n/a";
  return text;
}

// The baselines that fit nothing: the test run's scores.csv rows, copied.
void copy_baselines(std::ostream& out, const fs::path& folder, const RunInfo& run) {
  const CsvTable scores = CsvTable::read(folder / "scores.csv");
  const std::size_t method = scores.column("method");
  const std::vector<std::string> columns = {"subset", "n_steps"};
  std::vector<std::string> score_columns = {"log_score", "crps", "spread", "mode_error"};
  for (int b = 0; b < kPitBins; ++b) score_columns.push_back("pit" + std::to_string(b));
  for (const CsvRow& row : scores.rows()) {
    const std::string& name = row.text(method);
    if (name != "uniform-heading" && name != "prior-predictive") continue;
    out << run.experiment << ',' << run.ai << ',' << run.set << ',' << name << ",none,"
        << row.text(scores.column("subset")) << ',' << row.text(scores.column("n_steps"))
        << ",none,n/a,n/a," << row.text(scores.column("temperature_name")) << ','
        << row.text(scores.column("temperature"));
    for (const std::string& column : score_columns) out << ',' << row.text(scores.column(column));
    out << ',' << row.text(scores.column("note")) << '\n';
  }
}

void score_test_run(std::ostream& out, const fs::path& folder, const RunInfo& run,
                    const std::vector<Fit>& fits, const std::string& train_sets,
                    FieldEvaluation field_evaluation) {
  const Trajectory trajectory =
      read_trajectory({folder / "trajectory.transitions.csv", folder / "trajectory.obstacles.csv"});
  HeldOutForecaster forecaster(fits, run, field_evaluation);
  std::vector<ForecastScorer> scorers;
  for (const Fit& fit : fits) scorers.emplace_back(fit.method);
  HeadingForecast forecast;
  for (int k = 0; k < trajectory.size(); ++k) {
    const auto u = static_cast<std::size_t>(k);
    const Transition& step = trajectory.transitions[u];
    forecaster.evaluate(step, trajectory.obstacles[u]);
    for (std::size_t f = 0; f < fits.size(); ++f) {
      const Fit& fit = fits[f];
      if (!fit.note.empty() || fit.kind == Forecast::kCopied) continue;
      if (!contains(fit.subset, step.controller)) continue;
      if (forecaster.forecast(f, forecast)) scorers[f].add(forecast, step);
    }
  }
  for (std::size_t f = 0; f < fits.size(); ++f) {
    const Fit& fit = fits[f];
    if (fit.kind == Forecast::kCopied) continue;
    const ForecastScores scored = scorers[f].finish();
    const ForecastScoreSums& sums = scored.subsets[static_cast<std::size_t>(fit.subset)];
    if (fit.note.empty() && sums.n == 0) continue;  // no steps of this subset: no row
    write_prefix(out, run, fit, sums.n, train_sets);
    if (!fit.note.empty()) {
      out << na_scores() << ',' << fit.note << '\n';
      continue;
    }
    write_forecast_score_cells(out, sums);
    out << ",\n";
  }
  copy_baselines(out, folder, run);
}

std::optional<FieldParameters> truth_of(const CsvTable& table, const CsvRow& row,
                                        const char* alpha_column) {
  const std::vector<std::string>& header = table.header();
  if (std::find(header.begin(), header.end(), "sigma") == header.end() ||
      std::find(header.begin(), header.end(), alpha_column) == header.end()) {
    return std::nullopt;  // a table without the truth (an imported trajectory's)
  }
  const auto sigma = optional_number(row, table.column("sigma"));
  const auto alpha = optional_number(row, table.column(alpha_column));
  if (!sigma || !alpha) return std::nullopt;
  return FieldParameters{*sigma, *alpha};
}

// The runs of each AI with a stored trajectory, in the order the AIs first appear.
std::vector<std::vector<RunInfo>> runs_by_ai(const fs::path& run_root,
                                             const std::vector<std::string>& runs) {
  std::vector<std::string> ais;
  std::map<std::string, std::vector<RunInfo>> by_ai;
  for (const std::string& id : runs) {
    const CsvTable table = CsvTable::read(run_root / id / "runs.csv");
    if (table.rows().empty()) continue;
    const CsvRow& row = table.rows().front();
    RunInfo info{id,
                 row.text(table.column("experiment")),
                 row.text(table.column("ai")),
                 row.text(table.column("set")),
                 truth_of(table, row, "alpha"),
                 truth_of(table, row, "secondary_alpha")};
    if (info.ai == "n/a" || !fs::exists(stored_file(run_root / id / "trajectory.transitions.csv")))
      continue;
    if (!by_ai.count(info.ai)) ais.push_back(info.ai);
    by_ai[info.ai].push_back(info);
  }
  std::vector<std::vector<RunInfo>> groups;
  for (const std::string& ai : ais) groups.push_back(by_ai.at(ai));
  return groups;
}

}  // namespace

void write_held_out_table(std::ostream& out, const fs::path& results,
                          const std::vector<std::string>& runs, FieldEvaluation field_evaluation,
                          int threads) {
  const fs::path run_root = results / "runs";
  // Each AI's fits on its training runs, then every test run scored on its own, in parallel:
  // the fits are read only, and the rows are written in run order whatever the threads.
  struct Split {
    std::vector<Fit> fits;
    std::string train_sets;
  };
  struct Test {
    std::size_t split;  ///< index into splits
    RunInfo run;
    std::string rows;
  };
  std::vector<Split> splits;
  std::vector<Test> tests;
  for (const std::vector<RunInfo>& group : runs_by_ai(run_root, runs)) {
    if (group.size() < 2) continue;
    const std::size_t train = group.size() / 2;
    const std::vector<RunInfo> training(group.begin(), group.begin() + static_cast<long>(train));
    std::vector<std::string> sets;
    for (const RunInfo& run : training) sets.push_back(run.set);
    splits.push_back({fit_on(run_root, training), join(sets, ";")});
    for (std::size_t k = train; k < group.size(); ++k) {
      tests.push_back({splits.size() - 1, group[k], ""});
    }
  }
  // A test run's every step is simulated.
  for_each_in_parallel(tests.size(), threads, [&](std::size_t k) {
    std::ostringstream rows;
    const Split& split = splits[tests[k].split];
    score_test_run(rows, run_root / tests[k].run.id, tests[k].run, split.fits, split.train_sets,
                   field_evaluation);
    tests[k].rows = rows.str();
  });
  out << "experiment,ai,set,method,identical_methods,subset,n_steps,train_sets,sigma,"
         "alpha,temperature_name,temperature,"
      << forecast_score_header() << ",note\n";
  for (const Test& test : tests) out << test.rows;
}

}  // namespace abcirl

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>
#include <abcirl/core/hash.h>
#include <abcirl/results/load_results.h>
#include <abcirl/results/naming.h>
#include <abcirl/world/trajectory_io.h>

namespace abcirl {
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

constexpr int kEpsilonBins = 181;  // eps = 0..180 degrees (docs/formats.md)
constexpr int kEntropyBins = 72;   // h0 = [0, 0.1) .. h71 = [7.1, 7.2)
constexpr const char* kSidecar = "experiment.json";

// Reads files through one place so that every input that can change the report (all but
// timings.csv) enters the input fingerprint, in reading order.
class InputReader {
 public:
  explicit InputReader(fs::path root) : root_(std::move(root)) {}

  std::string text(const fs::path& path, bool fingerprinted = true) {
    std::string content = read_file(path);
    if (fingerprinted) {
      fingerprint_.add(fs::relative(path, root_).generic_string());
      fingerprint_.add(std::string_view("\0", 1));
      fingerprint_.add(content);
      fingerprint_.add(std::string_view("\0", 1));
    }
    return content;
  }

  CsvTable table(const fs::path& path, bool fingerprinted = true) {
    return CsvTable::parse(text(path, fingerprinted), path.string());
  }

  std::string fingerprint() const { return fingerprint_.hex(); }

 private:
  fs::path root_;
  Fingerprint fingerprint_;
};

// Column indices of a table, looked up by name so that a missing column names the file.
class Columns {
 public:
  explicit Columns(const CsvTable& table) : table_(table) {}
  std::size_t operator()(std::string_view name) const { return table_.column(name); }

 private:
  const CsvTable& table_;
};

std::optional<double> optional_number(const CsvRow& row, std::size_t column) {
  if (row.text(column) == "n/a") return std::nullopt;
  return row.number(column);
}

int positive_int(const CsvRow& row, std::size_t column, const std::string& expected) {
  const long long value = row.integer(column);
  if (value < 1 || value > 1000000000) row.fail(column, expected);
  return static_cast<int>(value);
}

int count_int(const CsvRow& row, std::size_t column) {
  const long long value = row.integer(column);
  if (value < 0 || value > 1000000000) row.fail(column, "a count >= 0");
  return static_cast<int>(value);
}

double share(const CsvRow& row, std::size_t column) {
  const double value = row.number(column);
  if (value < 0.0 || value > 1.0) row.fail(column, "a share in [0, 1]");
  return value;
}

std::string subset_of(const CsvRow& row, std::size_t column) {
  const std::string& text = row.text(column);
  if (text != "all" && text != "primary" && text != "secondary") {
    row.fail(column, "all, primary or secondary");
  }
  return text;
}

std::string method_of(const CsvRow& row, std::size_t column) {
  const std::string& text = row.text(column);
  if (text.empty()) row.fail(column, "a method label");
  return text;
}

// The leading columns every table shares (docs/formats.md, "Common columns").
struct Leading {
  std::size_t experiment, ai, set;
};

Leading leading_columns(const CsvTable& table) {
  const Columns column(table);
  return {column("experiment"), column("ai"), column("set")};
}

void check_experiment(const CsvRow& row, const Leading& leading, const std::string& name) {
  if (row.text(leading.experiment) != name) {
    row.fail(leading.experiment, "'" + name + "', the experiment of this folder");
  }
}

// Reads the rows of one table of one experiment folder: the leading columns are looked up
// first (so a table without them names those), checked and filled here for every table alike;
// each table reads its own columns with `read_rest`.
class RecordReader {
 public:
  RecordReader(const CsvTable& table, std::string experiment)
      : table_(table), leading_(leading_columns(table)), experiment_(std::move(experiment)) {}

  template <typename Record, typename ReadRest>
  void read_into(std::vector<Record>& records, ReadRest read_rest) const {
    for (const CsvRow& row : table_.rows()) {
      check_experiment(row, leading_, experiment_);
      Record record;
      record.ai = positive_int(row, leading_.ai, "an AI index >= 1");
      record.set = row.integer(leading_.set);
      read_rest(row, record);
      records.push_back(std::move(record));
    }
  }

 private:
  const CsvTable& table_;
  Leading leading_;
  std::string experiment_;
};

// A RecordReader for the per-method tables: their method, subset and n_steps columns are
// looked up, checked and filled here too, for every such table alike.
class MethodRowReader {
 public:
  MethodRowReader(const CsvTable& table, std::string experiment)
      : records_(table, std::move(experiment)),
        method_(table.column("method")),
        subset_(table.column("subset")),
        n_steps_(table.column("n_steps")) {}

  template <typename Record, typename ReadRest>
  void read_into(std::vector<Record>& records, ReadRest read_rest) const {
    records_.read_into(records, [&](const CsvRow& row, Record& record) {
      record.method = method_of(row, method_);
      record.subset = subset_of(row, subset_);
      record.n_steps = count_int(row, n_steps_);
      read_rest(row, record);
    });
  }

 private:
  RecordReader records_;
  std::size_t method_, subset_, n_steps_;
};

const Json& require_key(const Json& object, const std::string& key, const fs::path& path) {
  if (!object.is_object() || !object.contains(key)) {
    throw InputError(path.string() + ": missing key '" + key + "'");
  }
  return object.at(key);
}

std::string require_string(const Json& object, const std::string& key, const fs::path& path) {
  const Json& value = require_key(object, key, path);
  if (!value.is_string()) {
    throw InputError(describe_bad_value(path.string(), key, value.dump(), "a string"));
  }
  return value.get<std::string>();
}

// Fills the sidecar fields of `experiment` and returns the sidecar's kind.
std::string read_sidecar(InputReader& reader, ExperimentResults& experiment) {
  const fs::path path = experiment.folder / kSidecar;
  Json sidecar;
  try {
    sidecar = Json::parse(reader.text(path));
  } catch (const Json::parse_error& error) {
    throw InputError(path.string() + ": invalid JSON: " + error.what());
  }
  experiment.name = require_string(sidecar, "experiment", path);
  experiment.version = require_string(sidecar, "version", path);
  experiment.source_fingerprint = require_string(sidecar, "source_fingerprint", path);
  if (sidecar.contains("batch_fingerprint") && sidecar["batch_fingerprint"].is_string()) {
    experiment.batch_fingerprint = sidecar["batch_fingerprint"].get<std::string>();
  }
  const Json& config = require_key(sidecar, "config", path);
  if (!config.is_object()) {
    throw InputError(describe_bad_value(path.string(), "config", config.dump(), "an object"));
  }
  experiment.config_fingerprint = fingerprint(config.dump());
  experiment.config_json = config.dump(2);
  if (config.contains("description") && config["description"].is_string()) {
    experiment.description = config["description"].get<std::string>();
  }
  if (config.contains("max_transitions") && config["max_transitions"].is_number_integer()) {
    experiment.max_transitions = config["max_transitions"].get<int>();
  }
  if (config.contains("sweep_of") && config["sweep_of"].is_string()) {
    experiment.sweep_of = config["sweep_of"].get<std::string>();
  }
  if (config.contains("secondary") && config["secondary"].is_object()) {
    const Json& alpha = require_key(config["secondary"], "alpha", path);
    if (!alpha.is_number()) {
      throw InputError(
          describe_bad_value(path.string(), "config.secondary.alpha", alpha.dump(), "a number"));
    }
    experiment.secondary_alpha = alpha.get<double>();
  }
  if (sidecar.contains("seeds") && sidecar["seeds"].is_array()) {
    for (const Json& seed : sidecar["seeds"]) {
      if (seed.is_number_integer()) experiment.seeds.push_back(seed.get<long long>());
    }
  }
  experiment.per_step = "first";
  if (sidecar.contains("output") && sidecar["output"].is_object() &&
      sidecar["output"].contains("per_step") && sidecar["output"]["per_step"].is_string()) {
    experiment.per_step = sidecar["output"]["per_step"].get<std::string>();
  }
  for (const auto& [key, list] : {std::pair{"runs", &experiment.sidecar_runs},
                                  std::pair{"methods", &experiment.sidecar_methods}}) {
    const Json& value = require_key(sidecar, key, path);
    if (!value.is_array()) {
      throw InputError(path.string() + ": '" + key + "' is not an array: expected a list of names");
    }
    for (const Json& item : value) {
      if (!item.is_string()) {
        throw InputError(path.string() + ": '" + key + "' holds " + item.dump() +
                         ": expected a list of names");
      }
      list->push_back(item.get<std::string>());
    }
  }
  return sidecar.value("kind", std::string());
}

// The tables must hold what experiment.json says: one runs.csv row per listed run, rows of
// listed runs and methods only (and `mle`, the pooled fit, and `switching`, the timing rows of
// the switching fit), and no row twice, which would count twice in every summary.
void check_rows_against_sidecar(const ExperimentResults& experiment) {
  const std::set<std::string> runs(experiment.sidecar_runs.begin(), experiment.sidecar_runs.end());
  std::set<std::string> methods(experiment.sidecar_methods.begin(),
                                experiment.sidecar_methods.end());
  methods.insert("mle");
  methods.insert("switching");
  const fs::path& folder = experiment.folder;
  const std::string listed = " (experiment.json lists " + std::to_string(runs.size()) +
                             " runs and " + std::to_string(experiment.sidecar_methods.size()) +
                             " methods)";
  const auto check = [&](const std::string& table, const auto& records, auto key_of) {
    std::set<std::string> seen;
    for (const auto& record : records) {
      const std::string run = run_folder_name(record.ai, record.set);
      if (!runs.count(run)) {
        throw InputError((folder / table).string() + ": a row of run " + run +
                         ": expected only the runs of experiment.json" + listed);
      }
      if constexpr (requires { record.method; }) {
        if (record.method != "n/a" && !methods.count(record.method)) {
          throw InputError((folder / table).string() + ": a row of method " + record.method +
                           ": expected only the methods of experiment.json" + listed);
        }
      }
      const std::string key = key_of(record);
      if (!key.empty() && !seen.insert(run + " " + key).second) {
        throw InputError((folder / table).string() + ": the row of run " + run + ", " + key +
                         " appears twice: expected each once" + listed);
      }
    }
  };
  check("runs.csv", experiment.runs, [](const RunRecord&) { return std::string("-"); });
  check("r2.csv", experiment.r2, [](const R2Record& r) {
    return "method " + r.method + ", subset " + r.subset + ", predictor " + r.predictor;
  });
  check("epsilon.csv", experiment.epsilon,
        [](const EpsilonRecord& r) { return "method " + r.method + ", subset " + r.subset; });
  check("entropy.csv", experiment.entropy,
        [](const EntropyRecord& r) { return "method " + r.method + ", subset " + r.subset; });
  check("estimates.csv", experiment.estimates,
        [](const EstimateRecord& r) { return "method " + r.method + ", subset " + r.subset; });
  check("snapshots.csv", experiment.snapshots, [](const SnapshotRecord&) { return std::string(); });
  check("timings.csv", experiment.timings, [](const TimingRecord&) { return std::string(); });
  if (experiment.runs.size() != runs.size()) {
    throw InputError((folder / "runs.csv").string() + ": " +
                     std::to_string(experiment.runs.size()) + " rows: expected one per run" +
                     listed);
  }
  // A header-only table has nothing to summarise or plot (gnuplot fails on an empty series).
  for (const auto& [table, empty] : {std::pair{"r2.csv", experiment.r2.empty()},
                                     std::pair{"epsilon.csv", experiment.epsilon.empty()},
                                     std::pair{"entropy.csv", experiment.entropy.empty()},
                                     std::pair{"estimates.csv", experiment.estimates.empty()}}) {
    if (empty) {
      throw InputError((folder / table).string() +
                       ": no rows (a header only): expected rows for its runs and methods" +
                       listed);
    }
  }
}

void read_runs(const CsvTable& table, ExperimentResults& experiment) {
  const RecordReader reader(table, experiment.name);
  const Columns column(table);
  const std::size_t sigma = column("sigma"), alpha = column("alpha"),
                    secondary = column("secondary_alpha"), steps = column("steps"),
                    goals = column("goals_collected"), collisions = column("collisions"),
                    primary = column("primary_share");
  reader.read_into(experiment.runs, [&](const CsvRow& row, RunRecord& run) {
    run.sigma = row.number(sigma);
    run.alpha = row.number(alpha);
    run.secondary_alpha = optional_number(row, secondary);
    run.steps = count_int(row, steps);
    run.goals_collected = count_int(row, goals);
    run.collisions = count_int(row, collisions);
    run.primary_share = share(row, primary);
  });
  if (experiment.runs.empty()) throw InputError(table.source() + ": no runs (no rows)");
}

// Each run's trajectory checksum, from the files its run.json records.
void read_trajectory_checksums(InputReader& reader, ExperimentResults& experiment) {
  for (RunRecord& run : experiment.runs) {
    const fs::path sidecar =
        experiment.folder / "runs" / run_folder_name(run.ai, run.set) / "run.json";
    if (!fs::exists(sidecar)) continue;
    const Json json = Json::parse(reader.text(sidecar), nullptr, false);
    if (json.is_object() && json.contains("files") && json.at("files").is_object() &&
        json.at("files").contains("trajectory.transitions.csv") &&
        json.at("files").at("trajectory.transitions.csv").is_string()) {
      run.trajectory_checksum =
          json.at("files").at("trajectory.transitions.csv").get<std::string>();
    }
  }
}

void read_r2(const CsvTable& table, ExperimentResults& experiment) {
  const MethodRowReader reader(table, experiment.name);
  const Columns column(table);
  const std::size_t predictor = column("predictor"), r2 = column("r2"),
                    r2_positions = column("r2_positions");
  reader.read_into(experiment.r2, [&](const CsvRow& row, R2Record& record) {
    record.predictor = row.text(predictor);
    if (record.predictor.empty()) row.fail(predictor, "a predictor name");
    record.r2 = optional_number(row, r2);
    record.r2_positions = optional_number(row, r2_positions);
  });
}

std::vector<std::size_t> numbered_columns(const CsvTable& table, const std::string& prefix,
                                          int count) {
  std::vector<std::size_t> columns;
  for (int k = 0; k < count; ++k) columns.push_back(table.column(prefix + std::to_string(k)));
  return columns;
}

void read_epsilon(const CsvTable& table, ExperimentResults& experiment) {
  const MethodRowReader reader(table, experiment.name);
  const std::vector<std::size_t> bins = numbered_columns(table, "p", kEpsilonBins);
  reader.read_into(experiment.epsilon, [&](const CsvRow& row, EpsilonRecord& record) {
    for (const std::size_t bin : bins) {
      const double p = row.number(bin);
      if (p < -1e-9 || p > 1.0 + 1e-9) row.fail(bin, "a probability in [0, 1]");
      record.probability.push_back(p);
    }
  });
}

void read_entropy(const CsvTable& table, ExperimentResults& experiment) {
  const MethodRowReader reader(table, experiment.name);
  const Columns column(table);
  const std::size_t mean = column("mean"), median = column("median"),
                    near_max = column("near_max_share");
  const std::vector<std::size_t> bins = numbered_columns(table, "h", kEntropyBins);
  reader.read_into(experiment.entropy, [&](const CsvRow& row, EntropyRecord& record) {
    record.mean = row.number(mean);
    record.median = row.number(median);
    record.near_max_share = share(row, near_max);
    for (const std::size_t bin : bins) record.histogram.push_back(count_int(row, bin));
  });
}

void read_estimates(const CsvTable& table, ExperimentResults& experiment) {
  const MethodRowReader reader(table, experiment.name);
  const Columns column(table);
  const std::size_t true_sigma = column("true_sigma"), true_alpha = column("true_alpha"),
                    sigma = column("sigma"), alpha = column("alpha"), beta = column("beta"),
                    se_sigma = column("se_sigma"), se_alpha = column("se_alpha"),
                    se_log_beta = column("se_log_beta"),
                    robust_se_sigma = column("robust_se_sigma"),
                    robust_se_alpha = column("robust_se_alpha"),
                    robust_se_log_beta = column("robust_se_log_beta"), nll = column("nll"),
                    profile_gap = column("profile_gap"),
                    sigma_identified = column("sigma_identified"), status = column("status"),
                    evaluations = column("evaluations");
  reader.read_into(experiment.estimates, [&](const CsvRow& row, EstimateRecord& record) {
    record.true_sigma = optional_number(row, true_sigma);
    record.true_alpha = optional_number(row, true_alpha);
    record.sigma = optional_number(row, sigma);
    record.alpha = optional_number(row, alpha);
    record.beta = optional_number(row, beta);
    record.se_sigma = optional_number(row, se_sigma);
    record.se_alpha = optional_number(row, se_alpha);
    record.se_log_beta = optional_number(row, se_log_beta);
    record.robust_se_sigma = optional_number(row, robust_se_sigma);
    record.robust_se_alpha = optional_number(row, robust_se_alpha);
    record.robust_se_log_beta = optional_number(row, robust_se_log_beta);
    record.nll = optional_number(row, nll);
    record.profile_gap = optional_number(row, profile_gap);
    record.sigma_identified = row.text(sigma_identified) != "no";
    record.status = row.text(status);
    if (row.text(evaluations) != "n/a") record.evaluations = row.integer(evaluations);
  });
}

// The forecast score columns scores.csv and held_out.csv share.
class ForecastScoreColumns {
 public:
  explicit ForecastScoreColumns(const CsvTable& table)
      : temperature_name_(table.column("temperature_name")),
        temperature_(table.column("temperature")),
        log_score_(table.column("log_score")),
        crps_(table.column("crps")),
        spread_(table.column("spread")),
        mode_error_(table.column("mode_error")) {
    for (int b = 0; b < kPitBinCount; ++b) pit_.push_back(table.column("pit" + std::to_string(b)));
  }

  void read(const CsvRow& row, ForecastScoreRecord& record) const {
    const std::string& name = row.text(temperature_name_);
    record.temperature_name = name == "n/a" ? "" : name;
    record.temperature = optional_number(row, temperature_);
    record.log_score = optional_number(row, log_score_);
    record.crps = optional_number(row, crps_);
    record.spread = optional_number(row, spread_);
    record.mode_error = optional_number(row, mode_error_);
    record.pit.clear();
    if (row.text(pit_.front()) == "n/a") return;
    for (const std::size_t column : pit_) {
      record.pit.push_back(static_cast<int>(row.integer(column)));
    }
  }

 private:
  static constexpr int kPitBinCount = 20;
  std::size_t temperature_name_, temperature_, log_score_, crps_, spread_, mode_error_;
  std::vector<std::size_t> pit_;
};

void read_scores(const CsvTable& table, ExperimentResults& experiment) {
  const MethodRowReader reader(table, experiment.name);
  const ForecastScoreColumns scores(table);
  reader.read_into(experiment.scores,
                   [&](const CsvRow& row, ScoreRecord& record) { scores.read(row, record); });
}

void read_held_out(const CsvTable& table, ExperimentResults& experiment) {
  const MethodRowReader reader(table, experiment.name);
  const Columns column(table);
  const ForecastScoreColumns scores(table);
  const std::size_t sigma = column("sigma"), alpha = column("alpha"),
                    identical = column("identical_methods");
  std::vector<HeldOutRecord> rows;
  std::vector<std::string> identical_methods;
  reader.read_into(rows, [&](const CsvRow& row, HeldOutRecord& record) {
    record.sigma = optional_number(row, sigma);
    record.alpha = optional_number(row, alpha);
    scores.read(row, record);
    identical_methods.push_back(row.text(identical));
  });
  // A row that stands for several methods is read once for each, the copies marked.
  for (std::size_t k = 0; k < rows.size(); ++k) {
    experiment.held_out.push_back(rows[k]);
    if (identical_methods[k] == "none") continue;
    std::size_t start = 0;
    while (start <= identical_methods[k].size()) {
      const std::size_t end =
          std::min(identical_methods[k].find(';', start), identical_methods[k].size());
      HeldOutRecord copy = rows[k];
      copy.method = identical_methods[k].substr(start, end - start);
      copy.identical_to = rows[k].method;
      experiment.held_out.push_back(std::move(copy));
      start = end + 1;
    }
  }
}

void read_snapshots(const CsvTable& table, ExperimentResults& experiment) {
  const RecordReader reader(table, experiment.name);
  const Columns column(table);
  const std::size_t method = column("method"), t = column("t"), cell = column("cell"),
                    sigma = column("sigma"), alpha = column("alpha"),
                    probability = column("probability");
  reader.read_into(experiment.snapshots, [&](const CsvRow& row, SnapshotRecord& record) {
    record.method = method_of(row, method);
    record.t = count_int(row, t);
    record.cell = count_int(row, cell);
    record.sigma = row.number(sigma);
    record.alpha = row.number(alpha);
    record.probability = share(row, probability);
  });
}

void read_timings(const CsvTable& table, ExperimentResults& experiment) {
  const RecordReader reader(table, experiment.name);
  const Columns column(table);
  const std::size_t method = column("method"), phase = column("phase"), seconds = column("seconds"),
                    evaluations = column("evaluations");
  reader.read_into(experiment.timings, [&](const CsvRow& row, TimingRecord& record) {
    record.method = method_of(row, method);
    record.phase = row.text(phase);
    if (record.phase.empty()) row.fail(phase, "a phase name");
    record.seconds = row.number(seconds);
    if (record.seconds < 0.0) row.fail(seconds, "seconds >= 0");
    record.evaluations = row.integer(evaluations);
  });
}

template <typename T>
void add_unique(std::vector<T>& list, const T& value) {
  if (std::find(list.begin(), list.end(), value) == list.end()) list.push_back(value);
}

void collect_methods(ExperimentResults& experiment) {
  for (const R2Record& r : experiment.r2) add_unique(experiment.methods, r.method);
  for (const EpsilonRecord& r : experiment.epsilon) add_unique(experiment.methods, r.method);
  for (const EntropyRecord& r : experiment.entropy) add_unique(experiment.methods, r.method);
  for (const EstimateRecord& r : experiment.estimates) add_unique(experiment.methods, r.method);
  for (const SnapshotRecord& r : experiment.snapshots) add_unique(experiment.methods, r.method);
  for (const TimingRecord& r : experiment.timings) {
    if (r.method != "n/a") add_unique(experiment.methods, r.method);
  }
  for (const RunRecord& run : experiment.runs) add_unique(experiment.ais, run.ai);
}

// Fig. 9: the entropy of every step of the first run of each AI, for every method with
// per-step results (r2.csv lists them).
void read_step_series(InputReader& reader, ExperimentResults& experiment) {
  if (experiment.per_step == "none") return;
  std::vector<std::string> methods;
  for (const R2Record& r : experiment.r2) add_unique(methods, r.method);
  for (const int ai : experiment.ais) {
    const auto first = std::find_if(experiment.runs.begin(), experiment.runs.end(),
                                    [&](const RunRecord& run) { return run.ai == ai; });
    for (const std::string& method : methods) {
      const fs::path path = experiment.folder / "runs" / run_folder_name(ai, first->set) / "steps" /
                            (method_slug(method) + ".csv");
      const CsvTable table = reader.table(path);
      const std::size_t t = table.column("t"), entropy = table.column("entropy"),
                        controller = table.column("controller");
      StepSeries series{ai, first->set, method, {}};
      for (const CsvRow& row : table.rows()) {
        const std::optional<double> value = optional_number(row, entropy);
        if (value) {
          series.steps.push_back({count_int(row, t), *value, row.text(controller) == "secondary"});
        }
      }
      experiment.step_series.push_back(std::move(series));
    }
  }
}

void read_snapshot_run(InputReader& reader, ExperimentResults& experiment) {
  if (experiment.snapshots.empty()) return;
  const SnapshotRecord& first = experiment.snapshots.front();
  const fs::path folder = experiment.folder / "runs" / run_folder_name(first.ai, first.set);
  const TrajectoryFiles files{folder / "trajectory.transitions.csv",
                              folder / "trajectory.obstacles.csv"};
  reader.text(files.transitions);  // fingerprint them; read_trajectory validates them
  reader.text(files.obstacles);
  experiment.snapshot_run = SnapshotRun{first.ai, first.set, read_trajectory(files)};
}

bool looks_like_results(const fs::path& folder) {
  if (fs::exists(folder / "runs")) return true;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() == ".csv") return true;
  }
  return false;
}

}  // namespace

ResultSet load_results(const fs::path& root) {
  if (!fs::is_directory(root)) {
    throw InputError(root.string() + ": results folder not found (run `abcirl run` first)");
  }
  ResultSet results;
  results.root = root;
  InputReader reader(root);
  std::vector<fs::path> folders;
  for (const fs::directory_entry& entry : fs::directory_iterator(root)) {
    if (entry.is_directory()) folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end(), [](const fs::path& a, const fs::path& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });
  for (const fs::path& folder : folders) {
    const std::string name = folder.filename().string();
    if (!fs::exists(folder / kSidecar)) {
      if (looks_like_results(folder)) {
        throw InputError((folder / kSidecar).string() +
                         ": missing (an incomplete or unmerged experiment folder)");
      }
      continue;  // not results at all (e.g. a report written inside the folder)
    }
    ExperimentResults experiment;
    experiment.folder = folder;
    const std::string kind = read_sidecar(reader, experiment);
    if (kind != "experiment") {
      results.ignored_folders.push_back(name + " (kind '" + kind + "')");
      continue;
    }
    read_runs(reader.table(folder / "runs.csv"), experiment);
    read_trajectory_checksums(reader, experiment);
    read_r2(reader.table(folder / "r2.csv"), experiment);
    read_epsilon(reader.table(folder / "epsilon.csv"), experiment);
    read_entropy(reader.table(folder / "entropy.csv"), experiment);
    read_estimates(reader.table(folder / "estimates.csv"), experiment);
    read_scores(reader.table(folder / "scores.csv"), experiment);
    read_held_out(reader.table(folder / "held_out.csv"), experiment);
    read_snapshots(reader.table(folder / "snapshots.csv"), experiment);
    read_timings(reader.table(folder / "timings.csv", /*fingerprinted=*/false), experiment);
    check_rows_against_sidecar(experiment);
    collect_methods(experiment);
    if (!experiment.sweep_of.empty()) {
      results.sweeps.push_back(std::move(experiment));
      continue;
    }
    read_step_series(reader, experiment);
    const bool first_with_snapshots =
        std::none_of(results.experiments.begin(), results.experiments.end(),
                     [](const ExperimentResults& e) { return e.snapshot_run.has_value(); });
    if (first_with_snapshots) read_snapshot_run(reader, experiment);
    for (const std::string& method : experiment.methods) add_unique(results.methods, method);
    for (const int ai : experiment.ais) add_unique(results.ais, ai);
    results.experiments.push_back(std::move(experiment));
  }
  if (results.experiments.empty()) {
    throw InputError(root.string() +
                     ": no experiment folders (subfolders with an experiment.json of kind "
                     "\"experiment\")");
  }
  results.input_fingerprint = reader.fingerprint();
  return results;
}

}  // namespace abcirl

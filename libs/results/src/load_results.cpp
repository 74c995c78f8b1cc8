#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/compressed_file.h>
#include <abcirl/core/csv.h>
#include <abcirl/core/error.h>
#include <abcirl/core/hash.h>
#include <abcirl/core/interrupt.h>
#include <abcirl/results/load_results.h>
#include <abcirl/results/naming.h>
#include <abcirl/results/verified_files.h>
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

  // The file's text. Unless it is a sidecar, it is verified against the checksums its
  // sidecars record (verify_checksum()) when verify_pending() is called: after the rows have been
  // checked, so that a malformed row is named by its line, and a table that is well formed but
  // not the batch's (cut at a line boundary, edited, another batch's) by its checksum.
  // A table is read from the file stored for it, plain or compressed (stored_file()); its
  // checksum and the fingerprint are of the stored bytes.
  std::string text(const fs::path& path, bool fingerprinted = true, bool verified = true) {
    const fs::path stored = stored_file(path);
    std::string content = read_file(stored);
    if (verified) pending_.emplace_back(stored, abcirl::fingerprint(content));
    if (fingerprinted) {
      fingerprint_.add(fs::relative(stored, root_).generic_string());
      fingerprint_.add(std::string_view("\0", 1));
      fingerprint_.add(content);
      fingerprint_.add(std::string_view("\0", 1));
    }
    return is_compressed(stored) ? decompress(content, stored.string()) : content;
  }

  CsvTable table(const fs::path& path, bool fingerprinted = true) {
    return CsvTable::parse(text(path, fingerprinted), stored_file(path).string());
  }

  // The experiment's table `name`, stored in each of its run folders `runs` (no table is stored
  // twice: docs/formats.md, "Results folders"), each part read as table() reads a file.
  CsvTable run_tables(const fs::path& folder, const std::vector<std::string>& runs,
                      const std::string& name, bool fingerprinted = true) {
    std::vector<CsvTable> parts;
    for (const std::string& run : runs) {
      parts.push_back(table(folder / "runs" / run / name, fingerprinted));
    }
    return CsvTable::concatenate(std::move(parts), (folder / "runs" / "*" / name).string());
  }

  std::string fingerprint() const { return fingerprint_.hex(); }

  void verify_pending() {
    for (const auto& [path, checksum] : pending_) verify_checksum(path, checksum);
    pending_.clear();
  }

 private:
  fs::path root_;
  Fingerprint fingerprint_;
  std::vector<std::pair<fs::path, std::string>> pending_;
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
    sidecar = Json::parse(reader.text(path, /*fingerprinted=*/true, /*verified=*/false));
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
  if (config.contains("prefix_of") && config["prefix_of"].is_string()) {
    experiment.prefix_of = config["prefix_of"].get<std::string>();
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
  // Absent from results written before sidecars described their methods.
  if (sidecar.contains("method_descriptions")) {
    experiment.method_descriptions =
        read_method_descriptions(sidecar["method_descriptions"].dump(), path.string());
  }
  return sidecar.value("kind", std::string());
}

// How messages name an experiment's table (in every run folder) and one run's part of it.
std::string run_tables_name(const fs::path& folder, const std::string& table) {
  return (folder / "runs" / "*" / table).string();
}
std::string run_table_name(const fs::path& folder, const std::string& run,
                           const std::string& table) {
  return stored_file(folder / "runs" / run / table).string();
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
        throw InputError(run_tables_name(folder, table) + ": a row of run " + run +
                         ": expected only the runs of experiment.json" + listed);
      }
      if constexpr (requires { record.method; }) {
        if (record.method != "n/a" && !methods.count(record.method)) {
          throw InputError(run_table_name(folder, run, table) + ": a row of method " +
                           record.method + ": expected only the methods of experiment.json" +
                           listed);
        }
      }
      const std::string key = key_of(record);
      if (!key.empty() && !seen.insert(run + " " + key).second) {
        throw InputError(run_table_name(folder, run, table) + ": the row of run " + run + ", " +
                         key + " appears twice: expected each once" + listed);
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
    throw InputError(run_tables_name(folder, "runs.csv") + ": " +
                     std::to_string(experiment.runs.size()) + " rows: expected one per run" +
                     listed);
  }
  // A header-only table has nothing to summarise or plot (gnuplot fails on an empty series).
  for (const auto& [table, empty] : {std::pair{"r2.csv", experiment.r2.empty()},
                                     std::pair{"epsilon.csv", experiment.epsilon.empty()},
                                     std::pair{"entropy.csv", experiment.entropy.empty()},
                                     std::pair{"estimates.csv", experiment.estimates.empty()}}) {
    if (empty) {
      throw InputError(run_tables_name(folder, table) +
                       ": no rows (a header only): expected rows for its runs and methods" +
                       listed);
    }
  }
}

// Every run and method of experiment.json has its row (subset all) in each per-method table: a
// table that lost some of its rows (one AI's) would otherwise be drawn as if complete, or
// leave gnuplot an empty series.
void check_every_run_has_rows(const ExperimentResults& experiment) {
  const auto check = [&](const std::string& table, const auto& records) {
    std::set<std::string> found;
    for (const auto& record : records) {
      if (record.subset == "all")
        found.insert(run_folder_name(record.ai, record.set) + " " + record.method);
    }
    for (const RunRecord& run : experiment.runs) {
      for (const std::string& method : experiment.sidecar_methods) {
        const std::string id = run_folder_name(run.ai, run.set);
        if (!found.count(id + " " + method)) {
          throw InputError(run_table_name(experiment.folder, id, table) + ": no row of run " + id +
                           ", method " + method +
                           ", subset all: expected one for every run and method of "
                           "experiment.json (a table cut short or edited)");
        }
      }
    }
  };
  check("r2.csv", experiment.r2);
  check("epsilon.csv", experiment.epsilon);
  check("entropy.csv", experiment.entropy);
  check("estimates.csv", experiment.estimates);
  check("scores.csv", experiment.scores);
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
    // The run sidecar is verified with its run folder (verify_run_folders).
    const Json json = Json::parse(reader.text(sidecar, /*fingerprinted=*/false, /*verified=*/false),
                                  nullptr, false);
    if (!json.is_object() || !json.contains("files") || !json.at("files").is_object()) continue;
    // Stored compressed or, by older versions, plain (docs/formats.md).
    for (const char* name : {"trajectory.transitions.csv.zst", "trajectory.transitions.csv"}) {
      if (json.at("files").contains(name) && json.at("files").at(name).is_string()) {
        run.trajectory_checksum = json.at("files").at(name).get<std::string>();
        break;
      }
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
    // 1 - SS_res / SS_tot is at most 1 (docs/model.md 5).
    if (record.r2 && *record.r2 > 1.0 + 1e-9) row.fail(r2, "an R-squared of at most 1");
    if (record.r2_positions && *record.r2_positions > 1.0 + 1e-9) {
      row.fail(r2_positions, "an R-squared of at most 1");
    }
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
                    robust_se_log_beta = column("robust_se_log_beta"),
                    hac_se_sigma = column("hac_se_sigma"), hac_se_alpha = column("hac_se_alpha"),
                    hac_se_log_beta = column("hac_se_log_beta"),
                    hac_bandwidth = column("hac_bandwidth"),
                    bootstrap_se_sigma = column("bootstrap_se_sigma"),
                    bootstrap_se_alpha = column("bootstrap_se_alpha"),
                    bootstrap_se_log_beta = column("bootstrap_se_log_beta"),
                    profile_lower_sigma = column("profile_lower_sigma"),
                    profile_upper_sigma = column("profile_upper_sigma"), nll = column("nll"),
                    corr = column("corr_sigma_alpha"), profile_gap = column("profile_gap"),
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
    record.hac_se_sigma = optional_number(row, hac_se_sigma);
    record.hac_se_alpha = optional_number(row, hac_se_alpha);
    record.hac_se_log_beta = optional_number(row, hac_se_log_beta);
    record.hac_bandwidth = optional_number(row, hac_bandwidth);
    record.bootstrap_se_sigma = optional_number(row, bootstrap_se_sigma);
    record.bootstrap_se_alpha = optional_number(row, bootstrap_se_alpha);
    record.bootstrap_se_log_beta = optional_number(row, bootstrap_se_log_beta);
    record.profile_lower_sigma = optional_number(row, profile_lower_sigma);
    record.profile_upper_sigma = optional_number(row, profile_upper_sigma);
    record.corr_sigma_alpha = optional_number(row, corr);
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

void read_closed_loop(const CsvTable& table, ExperimentResults& experiment) {
  const RecordReader reader(table, experiment.name);
  const Columns column(table);
  const std::size_t method = column("method"), policy = column("policy"), seeds = column("seeds"),
                    steps = column("steps"), goals = column("goals_collected"),
                    first = column("first_goal_steps"), first_seeds = column("first_goal_seeds"),
                    collisions = column("collisions"), near = column("distance_100"),
                    far = column("distance_500");
  reader.read_into(experiment.closed_loop, [&](const CsvRow& row, ClosedLoopRecord& record) {
    record.method = method_of(row, method);
    record.policy = row.text(policy);
    if (record.policy != "observed" && record.policy != "rl" && record.policy != "lmdp") {
      row.fail(policy, "observed, rl or lmdp");
    }
    record.seeds = count_int(row, seeds);
    record.steps = count_int(row, steps);
    record.goals_collected = optional_number(row, goals);
    record.first_goal_steps = optional_number(row, first);
    record.first_goal_seeds = count_int(row, first_seeds);
    record.collisions = optional_number(row, collisions);
    record.distance_100 = optional_number(row, near);
    record.distance_500 = optional_number(row, far);
  });
}

void read_paths(const CsvTable& table, ExperimentResults& experiment) {
  const RecordReader reader(table, experiment.name);
  const Columns column(table);
  const std::size_t selection = column("selection"), method = column("method"),
                    policy = column("policy"), t = column("t"), x = column("x"), y = column("y");
  reader.read_into(experiment.closed_loop_paths, [&](const CsvRow& row, PathRecord& record) {
    record.selection = row.text(selection);
    record.method = method_of(row, method);
    record.policy = row.text(policy);
    record.t = count_int(row, t);
    record.x = row.number(x);
    record.y = row.number(y);
  });
}

void read_profiles(const CsvTable& table, ExperimentResults& experiment) {
  const RecordReader reader(table, experiment.name);
  const Columns column(table);
  const std::size_t sigma = column("sigma"), alpha = column("alpha"), beta = column("beta"),
                    nll = column("nll");
  reader.read_into(experiment.profiles, [&](const CsvRow& row, ProfileRecord& record) {
    record.sigma = row.number(sigma);
    record.alpha = row.number(alpha);
    record.beta = row.number(beta);
    record.nll = row.number(nll);
  });
}

void read_run_posteriors(const CsvTable& table, ExperimentResults& experiment) {
  const RecordReader reader(table, experiment.name);
  const Columns column(table);
  const std::size_t method = column("method"), sigma = column("sigma"), alpha = column("alpha"),
                    log_posterior = column("log_posterior");
  reader.read_into(experiment.run_posteriors, [&](const CsvRow& row, RunPosteriorRecord& record) {
    record.method = method_of(row, method);
    record.sigma = row.number(sigma);
    record.alpha = row.number(alpha);
    record.log_posterior = row.number(log_posterior);
  });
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

// Reads one results folder into `results`: an experiment (or a bandwidth study of one), or
// the name of a folder of another kind, which the report's sections read themselves.
void read_experiment_folder(InputReader& reader, const fs::path& folder, ResultSet& results) {
  ExperimentResults experiment;
  experiment.folder = folder;
  const std::string kind = read_sidecar(reader, experiment);
  // The tables and the run folders are of one batch (the report reads every kind but infer).
  if (kind != "infer") verify_run_folders(folder);
  if (kind != "experiment") {
    results.ignored_folders.push_back(folder.filename().string() + " (kind '" + kind + "')");
    return;
  }
  const std::vector<std::string>& runs = experiment.sidecar_runs;
  read_runs(reader.run_tables(folder, runs, "runs.csv"), experiment);
  read_trajectory_checksums(reader, experiment);
  read_r2(reader.run_tables(folder, runs, "r2.csv"), experiment);
  read_epsilon(reader.run_tables(folder, runs, "epsilon.csv"), experiment);
  read_entropy(reader.run_tables(folder, runs, "entropy.csv"), experiment);
  read_estimates(reader.run_tables(folder, runs, "estimates.csv"), experiment);
  read_scores(reader.run_tables(folder, runs, "scores.csv"), experiment);
  read_held_out(reader.table(folder / "held_out.csv"), experiment);
  read_snapshots(reader.run_tables(folder, runs, "snapshots.csv"), experiment);
  read_timings(reader.run_tables(folder, runs, "timings.csv", /*fingerprinted=*/false), experiment);
  // Tables that older results and other layouts do not have.
  if (fs::exists(stored_file(folder / "held_out_closed_loop.csv"))) {
    read_closed_loop(reader.table(folder / "held_out_closed_loop.csv"), experiment);
    read_paths(reader.table(folder / "closed_loop_paths.csv"), experiment);
  }
  if (!runs.empty() && fs::exists(stored_file(folder / "runs" / runs.front() / "profile.csv"))) {
    read_profiles(reader.run_tables(folder, runs, "profile.csv"), experiment);
    read_run_posteriors(reader.run_tables(folder, runs, "run_posteriors.csv"), experiment);
  }
  check_rows_against_sidecar(experiment);
  check_every_run_has_rows(experiment);
  reader.verify_pending();
  // Tables abcirl may write without rows: said when the config asked for rows (snapshot steps,
  // an AI with two runs to fit on one and score on the other).
  std::map<int, int> runs_per_ai;
  for (const RunRecord& run : experiment.runs) ++runs_per_ai[run.ai];
  const bool held_out_expected = std::any_of(runs_per_ai.begin(), runs_per_ai.end(),
                                             [](const auto& ai) { return ai.second >= 2; });
  const bool snapshots_expected =
      experiment.config_json.find("\"snapshot_steps\": []") == std::string::npos;
  for (const auto& [table, empty] :
       {std::pair{stored_file(folder / "held_out.csv").string(),
                  experiment.held_out.empty() && held_out_expected},
        std::pair{run_tables_name(folder, "snapshots.csv"),
                  experiment.snapshots.empty() && snapshots_expected}}) {
    if (empty) {
      results.warnings.push_back(table + ": no rows: the report's parts that read it are n/a for " +
                                 experiment.name);
    }
  }
  collect_methods(experiment);
  for (const MethodDescription& method : experiment.method_descriptions) {
    if (!results.describe(method.label)) results.method_descriptions.push_back(method);
  }
  if (!experiment.sweep_of.empty()) {
    results.sweeps.push_back(std::move(experiment));
    return;
  }
  if (!experiment.prefix_of.empty()) {
    results.prefixes.push_back(std::move(experiment));
    return;
  }
  read_step_series(reader, experiment);
  const bool first_with_snapshots =
      std::none_of(results.experiments.begin(), results.experiments.end(),
                   [](const ExperimentResults& e) { return e.snapshot_run.has_value(); });
  if (first_with_snapshots) read_snapshot_run(reader, experiment);
  reader.verify_pending();
  for (const std::string& method : experiment.methods) add_unique(results.methods, method);
  for (const int ai : experiment.ais) add_unique(results.ais, ai);
  results.experiments.push_back(std::move(experiment));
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
    throw_if_interrupted();
    if (!fs::exists(folder / kSidecar)) {
      if (looks_like_results(folder)) {
        throw InputError((folder / kSidecar).string() +
                         ": missing (an incomplete or unmerged experiment folder)");
      }
      continue;  // not results at all (e.g. a report written inside the folder)
    }
    read_experiment_folder(reader, folder, results);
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

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>

#include <nlohmann/json.hpp>

#include <abcirl/abc/scheme.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/core/path_name.h>
#include <abcirl/experiments/config.h>
#include <abcirl/experiments/methods.h>

namespace abcirl {
namespace {

using Json = nlohmann::json;

constexpr int kMaxNesting = 64;  // JSON nesting levels accepted in a config
// A config is a few hundred bytes; its description is copied into every run.json. The bounds
// keep a mistaken or hostile file (a 100 MB description) from costing memory and disk in every
// run (docs/formats.md, Configs).
constexpr std::size_t kMaxConfigBytes = 1 << 20;
constexpr std::size_t kMaxDescriptionBytes = 4096;
// What a run must keep in memory for each of its steps (docs/performance.md, "Memory"): its
// obstacles' positions (16 bytes each), the switching fit's distance to every grid cell (8
// bytes each) and its per-step LMDP tables (360 headings of two controllers, 8 bytes each:
// 5760 bytes, the largest of the fits' per-step data), 16 bytes per method for the run's
// metrics, and about 0.5 kB more (measured). A config whose longest run would need more than
// kMaxRunBytes is refused with the figures, rather than failing hours later for want of memory.
constexpr double kStepBytes = 5760.0 + 512.0;
constexpr double kMaxRunBytes = 2.0 * 1024 * 1024 * 1024;

// Reads one JSON object, checking every key against the allowed set and the type and range of
// each value, so that errors name the key path and the value.
class ObjectReader {
 public:
  ObjectReader(const Json& object, std::string path, std::string source)
      : object_(object), path_(std::move(path)), source_(std::move(source)) {
    if (!object_.is_object()) fail(path_.empty() ? "(top level)" : path_, object_, "an object");
  }

  [[noreturn]] void fail(const std::string& key, const Json& value,
                         const std::string& expected) const {
    throw InputError(describe_bad_value(source_, key, value.dump(), expected));
  }

  std::string key(const std::string& name) const {
    return path_.empty() ? name : path_ + "." + name;
  }

  const Json* find(const std::string& name) {
    known_.insert(name);
    const auto found = object_.find(name);
    return found == object_.end() ? nullptr : &*found;
  }

  const Json& require(const std::string& name) {
    const Json* value = find(name);
    if (!value) throw InputError(source_ + ": missing key '" + key(name) + "'");
    return *value;
  }

  double number(const Json& value, const std::string& name, double low, double high, bool open_low,
                const std::string& expected) const {
    if (!value.is_number()) fail(name, value, expected);
    const double x = value.get<double>();
    const bool below = open_low ? !(x > low) : !(x >= low);
    if (!std::isfinite(x) || below || !(x <= high)) fail(name, value, expected);
    return x;
  }

  long long integer(const Json& value, const std::string& name, long long low, long long high,
                    const std::string& expected) const {
    if (!value.is_number_integer()) fail(name, value, expected);
    const long long x = value.get<long long>();
    if (x < low || x > high) fail(name, value, expected);
    return x;
  }

  std::string string(const Json& value, const std::string& name) const {
    if (!value.is_string()) fail(name, value, "a string");
    return value.get<std::string>();
  }

  const Json& array(const Json& value, const std::string& name, bool allow_empty) const {
    if (!value.is_array()) fail(name, value, "an array");
    if (!allow_empty && value.empty()) fail(name, value, "a non-empty array");
    return value;
  }

  /// Throws for any key that no accessor asked for.
  void finish() const {
    for (const auto& [name, value] : object_.items()) {
      if (!known_.count(name)) {
        std::string allowed;
        for (const std::string& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
        throw InputError(source_ + ": unknown key '" + key(name) + "' (value " + value.dump() +
                         "): expected one of: " + allowed);
      }
    }
  }

 private:
  const Json& object_;
  std::string path_;
  std::string source_;
  std::set<std::string> known_;
};

// nlohmann reports a byte offset; people want line and column.
std::string line_and_column(const std::string& text, std::size_t offset) {
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

// The secondary controller (key "secondary", docs/model.md 3): the study's engaged rule, or
// the stochastic hazard rule with its own keys; a key of the other rule is refused.
SecondaryConfig read_secondary(const Json& value, const std::string& source) {
  ObjectReader secondary(value, "secondary", source);
  SecondaryConfig parsed;
  parsed.alpha = secondary.number(secondary.require("alpha"), "secondary.alpha", 0.0, 1.0, false,
                                  "a number in [0, 1]");
  SwitchingOptions& rule = parsed.switching;
  if (const Json* r = secondary.find("rule")) {
    const std::string name = secondary.string(*r, "secondary.rule");
    if (name != "engaged" && name != "hazard") {
      secondary.fail("secondary.rule", *r, "\"engaged\" or \"hazard\"");
    }
    rule.rule = parse_takeover_rule(name);
  }
  if (const Json* d = secondary.find("trigger_distance")) {
    rule.trigger_distance =
        secondary.number(*d, "secondary.trigger_distance", 0.0, std::numeric_limits<double>::max(),
                         true, "a finite number > 0");
  }
  const bool hazard = rule.rule == TakeoverRule::kHazard;
  const auto only = [&](const char* key, bool allowed) {
    const Json* found = secondary.find(key);
    if (found && !allowed) {
      secondary.fail(
          std::string("secondary.") + key, *found,
          std::string("no such key with rule \"") + std::string(to_string(rule.rule)) + "\"");
    }
    return found;
  };
  if (const Json* n = only("engaged_steps", !hazard)) {
    rule.engaged_steps = static_cast<int>(
        secondary.integer(*n, "secondary.engaged_steps", 1, 1000000, "an integer in [1, 1000000]"));
  }
  if (const Json* h = only("hazard", hazard)) {
    rule.hazard = secondary.number(*h, "secondary.hazard", 0.0, 1.0, true, "a number in (0, 1]");
  }
  if (const Json* d = only("dwell", hazard)) {
    const Json& bounds = secondary.array(*d, "secondary.dwell", false);
    const std::string expected = "[min, max] with integers 1 <= min <= max <= 1000";
    if (bounds.size() != 2) secondary.fail("secondary.dwell", *d, expected);
    rule.dwell_min =
        static_cast<int>(secondary.integer(bounds[0], "secondary.dwell", 1, 1000, expected));
    rule.dwell_max = static_cast<int>(
        secondary.integer(bounds[1], "secondary.dwell", rule.dwell_min, 1000, expected));
  }
  if (const Json* seed = only("seed", hazard)) {
    rule.seed = static_cast<std::uint64_t>(secondary.integer(
        *seed, "secondary.seed", 0, std::numeric_limits<long long>::max(), "an integer >= 0"));
  }
  secondary.finish();
  return parsed;
}

// How the switching fit runs (key "switching", docs/switching.md).
SwitchingConfig read_switching(const Json& value, const std::string& source) {
  ObjectReader reader(value, "switching", source);
  SwitchingConfig parsed;
  if (const Json* models = reader.find("models")) {
    parsed.models.clear();
    const Json& list = reader.array(*models, "switching.models", false);
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string key = "switching.models[" + std::to_string(k) + "]";
      const std::string name = reader.string(list[k], key);
      if (name != "fixed" && name != "negative-binomial" && name != "nonparametric") {
        reader.fail(key, list[k], "\"fixed\", \"negative-binomial\" or \"nonparametric\"");
      }
      const TakeoverModel model = parse_takeover_model(name);
      if (std::find(parsed.models.begin(), parsed.models.end(), model) != parsed.models.end()) {
        reader.fail(key, list[k], "a model not listed before");
      }
      parsed.models.push_back(model);
    }
  }
  if (const Json* ablations = reader.find("ablations")) {
    if (!ablations->is_boolean()) reader.fail("switching.ablations", *ablations, "true or false");
    parsed.ablations = ablations->get<bool>();
  }
  reader.finish();
  return parsed;
}

FieldParameters read_parameters(ObjectReader& reader, const std::string& path) {
  const double sigma =
      reader.number(reader.require("sigma"), path + ".sigma", 0.0,
                    std::numeric_limits<double>::max(), true, "a finite number > 0");
  const double alpha = reader.number(reader.require("alpha"), path + ".alpha", 0.0, 1.0, false,
                                     "a number in [0, 1]");
  return {sigma, alpha};
}

// [low, high] with low < high, each within [min, max] (min exclusive when open_low).
std::pair<double, double> read_range(ObjectReader& reader, const Json& value,
                                     const std::string& path, double min, double max, bool open_low,
                                     const std::string& expected) {
  const Json& list = reader.array(value, path, false);
  if (list.size() != 2) reader.fail(path, value, "[low, high] with " + expected);
  const double low = reader.number(list[0], path + "[0]", min, max, open_low, expected);
  const double high = reader.number(list[1], path + "[1]", min, max, open_low, expected);
  if (!(low < high)) reader.fail(path, value, "[low, high] with low < high");
  return {low, high};
}

// A strictly ascending non-empty list of numbers within [min, max].
std::vector<double> read_axis(ObjectReader& reader, const Json& value, const std::string& path,
                              double min, double max, bool open_low, const std::string& expected) {
  const Json& list = reader.array(value, path, false);
  std::vector<double> axis;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string key = path + "[" + std::to_string(k) + "]";
    axis.push_back(reader.number(list[k], key, min, max, open_low, expected));
    if (k > 0 && !(axis[k] > axis[k - 1])) reader.fail(key, list[k], "values in ascending order");
  }
  return axis;
}

ThetaSample read_theta_sample(const Json& value, const std::string& source) {
  ObjectReader reader(value, "theta_sample", source);
  ThetaSample sample;
  if (const Json* prior = reader.find("prior")) {
    ObjectReader box(*prior, "theta_sample.prior", source);
    if (const Json* sigma = box.find("sigma")) {
      std::tie(sample.sigma_low, sample.sigma_high) =
          read_range(box, *sigma, "theta_sample.prior.sigma", 0.0,
                     std::numeric_limits<double>::max(), true, "finite numbers > 0");
    }
    if (const Json* alpha = box.find("alpha")) {
      std::tie(sample.alpha_low, sample.alpha_high) =
          read_range(box, *alpha, "theta_sample.prior.alpha", 0.0, 1.0, false, "numbers in [0, 1]");
    }
    box.finish();
  }
  sample.count = static_cast<int>(
      reader.integer(reader.require("count"), "theta_sample.count", 1, 1000000, "an integer > 0"));
  if (const Json* seed = reader.find("seed")) {
    sample.seed = static_cast<std::uint64_t>(reader.integer(*seed, "theta_sample.seed", 0,
                                                            std::numeric_limits<long long>::max(),
                                                            "an integer seed >= 0"));
  }
  reader.finish();
  return sample;
}

Demonstrator read_demonstrator(const Json& value, const std::string& path,
                               const std::string& source) {
  ObjectReader reader(value, path, source);
  Demonstrator demonstrator;
  demonstrator.kind = reader.string(reader.require("kind"), path + ".kind");
  if (const Json* count = reader.find("count")) {
    demonstrator.count =
        static_cast<int>(reader.integer(*count, path + ".count", 1, 1000000, "an integer > 0"));
  }
  if (demonstrator.kind == "lmdp") {
    if (const Json* beta = reader.find("beta")) {
      demonstrator.beta =
          reader.number(*beta, path + ".beta", 0.0, 1e12, true, "a finite number > 0");
    }
    if (const Json* prior = reader.find("beta_prior")) {
      if (reader.find("beta"))
        reader.fail(path + ".beta_prior", *prior, "either beta or beta_prior");
      demonstrator.beta_prior =
          read_range(reader, *prior, path + ".beta_prior", 0.0, 1e12, true, "finite numbers > 0");
    }
    if (const Json* seed = reader.find("seed")) {
      demonstrator.seed = static_cast<std::uint64_t>(reader.integer(
          *seed, path + ".seed", 0, std::numeric_limits<long long>::max(), "an integer seed >= 0"));
    }
  } else if (demonstrator.kind != "apf" && demonstrator.kind != "rl") {
    reader.fail(path + ".kind", *reader.find("kind"), "\"apf\", \"lmdp\" or \"rl\"");
  }
  reader.finish();
  return demonstrator;
}

// Refuses a config whose longest run (max_transitions steps) would keep more than
// kMaxRunBytes in memory (kStepBytes).
void check_run_memory(const ExperimentConfig& config, const std::string& source) {
  const double per_step =
      16.0 * config.world.obstacles.count +
      8.0 * static_cast<double>(config.grid_sigmas.size() * config.grid_alphas.size()) +
      16.0 * static_cast<double>(config.methods.size()) + kStepBytes;
  const double steps = config.world.max_transitions;
  if (steps * per_step <= kMaxRunBytes) return;
  throw InputError(describe_bad_value(
      source, "max_transitions", std::to_string(config.world.max_transitions),
      "at most " + std::to_string(static_cast<long long>(kMaxRunBytes / per_step)) +
          " steps: a run keeps about " + format_significant(per_step / 1000.0, 2) +
          " kB a step in memory (its " + std::to_string(config.world.obstacles.count) +
          " obstacles' positions, the switching fit's data; docs/performance.md, \"Memory\"), " +
          format_significant(steps * per_step / 1e9, 2) +
          " GB here, and at most 2 GiB is "
          "allowed"));
}

// Key "kind": one of the results' kinds, and one that fits the config, so that the report reads
// the results in the sections meant for them (docs/formats.md). Read after the truths, the
// demonstrators and the secondary.
void read_kind(ObjectReader& top, ExperimentConfig& config) {
  const Json* value = top.find("kind");
  if (value) config.kind = top.string(*value, "kind");
  const std::string& kind = config.kind;
  if (kind != "experiment" && kind != "switching" && kind != "sensitivity" &&
      kind != "calibration") {
    top.fail("kind", *value,
             "one of \"experiment\", \"switching\", \"sensitivity\", \"calibration\"");
  }
  const auto refuse = [&](const std::string& expected) {
    top.fail("kind", value ? *value : Json(kind), expected);
  };
  if (config.theta_sample && kind != "calibration") {
    refuse("\"calibration\" for a config with a theta_sample");
  }
  if (kind == "calibration" && !config.theta_sample) refuse("a theta_sample for \"calibration\"");
  const bool hazard = config.secondary && config.secondary->switching.rule == TakeoverRule::kHazard;
  if (kind == "switching" && !hazard)
    refuse("a secondary with \"rule\": \"hazard\" for \"switching\"");
  if (kind == "experiment" && hazard)
    refuse("\"switching\" for a secondary with \"rule\": \"hazard\"");
  if ((kind == "experiment" || kind == "switching") && !config.is_study_layout()) {
    refuse("\"sensitivity\" for runs other than the study's (ais, the APF demonstrator alone)");
  }
}

// The keys of the behaviour studies: prefix_of, closed_loop, identifiability, and the
// demonstrators' counts checked against the truths.
void read_behaviour_keys(ObjectReader& top, const std::string& source, ExperimentConfig& config) {
  if (const Json* value = top.find("prefix_of")) {
    config.prefix_of = top.string(*value, "prefix_of");
    if (config.prefix_of.empty()) top.fail("prefix_of", *value, "an experiment name");
  }
  if (const Json* value = top.find("closed_loop")) {
    ObjectReader closed_loop(*value, "closed_loop", source);
    config.closed_loop_seeds = static_cast<int>(closed_loop.integer(
        closed_loop.require("seeds"), "closed_loop.seeds", 0, 100000, "an integer in [0, 100000]"));
    closed_loop.finish();
  }
  if (const Json* value = top.find("identifiability")) {
    if (!value->is_boolean()) top.fail("identifiability", *value, "true or false");
    config.identifiability = value->get<bool>();
  }
  for (std::size_t k = 0; k < config.demonstrators.size(); ++k) {
    const std::optional<int> count = config.demonstrators[k].count;
    const std::size_t truths = config.theta_sample
                                   ? static_cast<std::size_t>(config.theta_sample->count)
                                   : config.ais.size();
    if (count && static_cast<std::size_t>(*count) > truths) {
      top.fail("demonstrators[" + std::to_string(k) + "].count", Json(*count),
               "at most the number of truths (" + std::to_string(truths) + ")");
    }
  }
}

// The config's JSON, refused when too large, too deep, not JSON or with a key twice in one
// object; errors name the line and column where nlohmann gives an offset.
Json parse_config_json(const std::string& text, const std::string& source) {
  if (text.size() > kMaxConfigBytes) {
    throw InputError(source + ": " + std::to_string(text.size()) + " bytes: expected at most " +
                     std::to_string(kMaxConfigBytes) + " bytes (a config)");
  }
  // The keys seen so far in each object being parsed, innermost last: JSON allows a key twice
  // and nlohmann keeps the last, which would silently drop the first value.
  std::vector<std::set<std::string>> keys;
  try {
    // A config is three levels deep. Refusing deep nesting bounds the recursion of dump(), which
    // error messages use to show a bad value: a 300000-deep array overflowed the stack.
    return Json::parse(text, [&source, &keys](int depth, Json::parse_event_t event, Json& parsed) {
      if (depth > kMaxNesting) {
        throw InputError(source + ": invalid JSON: nested deeper than " +
                         std::to_string(kMaxNesting) + " levels: expected a config (3 levels)");
      }
      if (event == Json::parse_event_t::object_start) {
        keys.emplace_back();
      } else if (event == Json::parse_event_t::object_end && !keys.empty()) {
        keys.pop_back();
      } else if (event == Json::parse_event_t::key && !keys.empty()) {
        const std::string key = parsed.get<std::string>();
        if (!keys.back().insert(key).second) {
          throw InputError(source + ": key '" + key +
                           "' appears twice in one object: expected each key once");
        }
      }
      return true;
    });
  } catch (const Json::parse_error& error) {
    throw InputError(source + ":" + line_and_column(text, error.byte == 0 ? 0 : error.byte - 1) +
                     ": invalid JSON: " + error.what());
  } catch (const Json::out_of_range& error) {
    // nlohmann refuses a number beyond double range ("1e400") with out_of_range, not
    // parse_error; it is bad input all the same (found by fuzzing).
    throw InputError(source + ": invalid JSON: " + error.what());
  }
}

// Keys "name" and "description".
void read_identity(ObjectReader& top, const std::string& source, ExperimentConfig& config) {
  config.name = top.string(top.require("name"), "name");
  require_path_name(config.name, source, "name");  // it names the results folder
  if (const Json* value = top.find("description")) {
    config.description = top.string(*value, "description");
    if (config.description.size() > kMaxDescriptionBytes) {
      throw InputError(describe_bad_value(
          source, "description", std::to_string(config.description.size()) + " bytes",
          "at most " + std::to_string(kMaxDescriptionBytes) + " bytes"));
    }
  }
}

// The truths (key "ais", or "theta_sample" drawn from a prior) and key "demonstrators".
void read_truths(ObjectReader& top, const std::string& source, ExperimentConfig& config) {
  const Json* ais_value = top.find("ais");
  const Json* sample_value = top.find("theta_sample");
  if (!ais_value && !sample_value) {
    throw InputError(source + ": missing key 'ais' (or 'theta_sample', truths drawn from a prior)");
  }
  if (ais_value && sample_value) {
    top.fail("theta_sample", *sample_value, "either 'ais' or 'theta_sample', not both");
  }
  if (ais_value) {
    const Json& ais = top.array(*ais_value, "ais", false);
    for (std::size_t k = 0; k < ais.size(); ++k) {
      const std::string path = "ais[" + std::to_string(k) + "]";
      ObjectReader ai(ais[k], path, source);
      config.ais.push_back(read_parameters(ai, path));
      ai.finish();
    }
  } else {
    config.theta_sample = read_theta_sample(*sample_value, source);
  }
  if (const Json* value = top.find("demonstrators")) {
    const Json& list = top.array(*value, "demonstrators", false);
    config.demonstrators.clear();
    for (std::size_t k = 0; k < list.size(); ++k) {
      config.demonstrators.push_back(
          read_demonstrator(list[k], "demonstrators[" + std::to_string(k) + "]", source));
    }
  }
}

// Key "grid", the support the grid methods infer on (the study's grid without it), and key
// "reference_posterior".
void read_grid(ObjectReader& top, const std::string& source, ExperimentConfig& config) {
  const GridPrior study = GridPrior::study_grid();
  config.grid_sigmas = study.sigmas();
  config.grid_alphas = study.alphas();
  if (const Json* value = top.find("grid")) {
    ObjectReader grid(*value, "grid", source);
    config.grid_sigmas = read_axis(grid, grid.require("sigmas"), "grid.sigmas", 0.0,
                                   std::numeric_limits<double>::max(), true, "a finite number > 0");
    config.grid_alphas = read_axis(grid, grid.require("alphas"), "grid.alphas", 0.0, 1.0, false,
                                   "a number in [0, 1]");
    grid.finish();
    if (config.grid_sigmas.size() * config.grid_alphas.size() > 100000) {
      grid.fail("grid", *value, "at most 100000 cells");
    }
  }
  if (const Json* value = top.find("reference_posterior")) {
    if (!value->is_boolean()) top.fail("reference_posterior", *value, "true or false");
    config.reference_posterior = value->get<bool>();
  }
}

// Keys "obstacle_sets" (distinct seeds), "max_transitions" and "obstacle_count".
void read_world(ObjectReader& top, ExperimentConfig& config) {
  const Json& sets = top.array(top.require("obstacle_sets"), "obstacle_sets", false);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::string key = "obstacle_sets[" + std::to_string(k) + "]";
    const auto seed = static_cast<std::uint64_t>(top.integer(
        sets[k], key, 0, std::numeric_limits<long long>::max(), "an integer seed >= 0"));
    // Two runs with one id would write one folder (and race with 2 threads).
    for (std::size_t j = 0; j < config.obstacle_sets.size(); ++j) {
      if (config.obstacle_sets[j] == seed) {
        top.fail(key, sets[k],
                 "a seed not listed before (obstacle_sets[" + std::to_string(j) + "])");
      }
    }
    config.obstacle_sets.push_back(seed);
  }
  config.world.max_transitions =
      static_cast<int>(top.integer(top.require("max_transitions"), "max_transitions", 1, 10000000,
                                   "an integer N in [1, 10000000]"));
  if (const Json* value = top.find("obstacle_count")) {
    config.world.obstacles.count = static_cast<int>(
        top.integer(*value, "obstacle_count", 1, 100000, "an integer in [1, 100000]"));
  }
}

// Keys "secondary" (only beside APF demonstrators) and "switching".
void read_takeover(ObjectReader& top, const std::string& source, ExperimentConfig& config) {
  if (const Json* value = top.find("secondary"); value && !value->is_null()) {
    config.secondary = read_secondary(*value, source);
    for (std::size_t k = 0; k < config.demonstrators.size(); ++k) {
      if (config.demonstrators[k].kind != "apf") {
        top.fail("demonstrators[" + std::to_string(k) + "].kind",
                 Json(config.demonstrators[k].kind), "\"apf\" with a secondary controller");
      }
    }
  }
  if (const Json* value = top.find("switching")) config.switching = read_switching(*value, source);
}

// Key "methods" (the default method list without it), each label parsed once by the registry;
// two labels of one method are refused.
void read_methods(ObjectReader& top, const std::string& source, ExperimentConfig& config) {
  std::vector<std::string> methods;
  if (const Json* value = top.find("methods")) {
    const Json& list = top.array(*value, "methods", false);
    for (std::size_t k = 0; k < list.size(); ++k) {
      methods.push_back(top.string(list[k], "methods[" + std::to_string(k) + "]"));
    }
  } else {
    methods = SchemeRegistry::instance().default_methods();
  }
  for (std::size_t k = 0; k < methods.size(); ++k) {
    const std::string what = source + ": 'methods[" + std::to_string(k) + "]'";
    config.methods.push_back(SchemeRegistry::instance().parse(methods[k], what));
  }
  if (const std::optional<std::pair<std::size_t, std::size_t>> twice =
          first_duplicate(method_labels(config.methods))) {
    top.fail("methods[" + std::to_string(twice->second) + "]", Json(methods[twice->second]),
             "a method not listed before: it is " + config.methods[twice->second].label() +
                 ", as methods[" + std::to_string(twice->first) + "] (" + methods[twice->first] +
                 ")");
  }
}

// What the runs record and how: keys "pooled_mle", "field_evaluation", "snapshot_steps" and
// "sweep_of".
void read_run_options(ObjectReader& top, ExperimentConfig& config) {
  if (const Json* value = top.find("pooled_mle")) {
    if (!value->is_boolean()) top.fail("pooled_mle", *value, "true or false");
    config.pooled_mle = value->get<bool>();
  }
  if (const Json* value = top.find("field_evaluation")) {
    config.field_evaluation = top.string(*value, "field_evaluation");
    if (config.field_evaluation != "fast" && config.field_evaluation != "reference") {
      top.fail("field_evaluation", *value, "\"fast\" or \"reference\"");
    }
  }
  if (const Json* value = top.find("snapshot_steps")) {
    const Json& list = top.array(*value, "snapshot_steps", true);
    for (std::size_t k = 0; k < list.size(); ++k) {
      // A run has at most max_transitions steps: a later index would silently snapshot nothing.
      config.snapshot_steps.insert(static_cast<int>(top.integer(
          list[k], "snapshot_steps[" + std::to_string(k) + "]", 0, config.world.max_transitions - 1,
          "a step index in [0, max_transitions - 1 = " +
              std::to_string(config.world.max_transitions - 1) + "]")));
    }
  }
  if (const Json* value = top.find("sweep_of")) {
    config.sweep_of = top.string(*value, "sweep_of");
    if (config.sweep_of.empty()) top.fail("sweep_of", *value, "an experiment name");
  }
}

}  // namespace

// The readers run in this order because later keys are checked against earlier ones (the
// demonstrators against the secondary, the snapshot steps against max_transitions, the kind
// against everything), and the first error found is the one reported.
ExperimentConfig parse_experiment_config(const std::string& text, const std::string& source) {
  register_all_methods();
  const Json root = parse_config_json(text, source);
  ExperimentConfig config;
  ObjectReader top(root, "", source);
  read_identity(top, source, config);
  read_truths(top, source, config);
  read_grid(top, source, config);
  read_world(top, config);
  read_takeover(top, source, config);
  read_methods(top, source, config);
  read_run_options(top, config);
  read_behaviour_keys(top, source, config);
  read_kind(top, config);
  top.finish();
  check_run_memory(config, source);
  return config;
}

ExperimentConfig read_experiment_config(const std::filesystem::path& path) {
  // The limit holds while reading, so a file that grows, or a link to /dev/zero, costs no more
  // than the limit; a FIFO or a device is refused without being read.
  return parse_experiment_config(read_file(path, kMaxConfigBytes), path.string());
}

std::string ExperimentConfig::canonical_json() const {
  Json json;
  json["name"] = name;
  json["description"] = description;
  // Written when it is not the default, so that the study's configs read back the same.
  if (kind != "experiment") json["kind"] = kind;
  // Truths come from either "ais" or "theta_sample"; only the one in use is written, so the
  // canonical text reads back as the same config.
  if (!theta_sample) {
    Json ai_list = Json::array();
    for (const FieldParameters& ai : ais)
      ai_list.push_back({{"sigma", ai.sigma}, {"alpha", ai.alpha}});
    json["ais"] = ai_list;
  }
  json["obstacle_sets"] = obstacle_sets;
  json["max_transitions"] = world.max_transitions;
  json["obstacle_count"] = world.obstacles.count;
  if (secondary) {
    const SwitchingOptions& rule = secondary->switching;
    json["secondary"] = {{"alpha", secondary->alpha}, {"trigger_distance", rule.trigger_distance}};
    // The study's rule is written as before, so its configs keep their fingerprints.
    if (rule.rule == TakeoverRule::kEngaged) {
      json["secondary"]["engaged_steps"] = rule.engaged_steps;
    } else {
      json["secondary"]["rule"] = std::string(to_string(rule.rule));
      json["secondary"]["hazard"] = rule.hazard;
      json["secondary"]["dwell"] = {rule.dwell_min, rule.dwell_max};
      json["secondary"]["seed"] = rule.seed;
    }
  } else {
    json["secondary"] = nullptr;
  }
  if (!switching.is_default()) {
    Json models = Json::array();
    for (const TakeoverModel model : switching.models)
      models.push_back(std::string(to_string(model)));
    json["switching"] = {{"models", models}, {"ablations", switching.ablations}};
  }
  json["methods"] = method_labels(methods);
  json["pooled_mle"] = pooled_mle;
  json["field_evaluation"] = field_evaluation;
  json["snapshot_steps"] = snapshot_steps;
  if (theta_sample) {
    json["theta_sample"] = {{"prior",
                             {{"sigma", {theta_sample->sigma_low, theta_sample->sigma_high}},
                              {"alpha", {theta_sample->alpha_low, theta_sample->alpha_high}}}},
                            {"count", theta_sample->count},
                            {"seed", theta_sample->seed}};
  }
  Json demonstrator_list = Json::array();
  for (const Demonstrator& demonstrator : demonstrators) {
    Json entry = {{"kind", demonstrator.kind}};
    if (demonstrator.kind == "lmdp") {
      if (demonstrator.beta_prior) {
        entry["beta_prior"] = {demonstrator.beta_prior->first, demonstrator.beta_prior->second};
      } else {
        entry["beta"] = demonstrator.beta;
      }
      entry["seed"] = demonstrator.seed;
    }
    if (demonstrator.count) entry["count"] = *demonstrator.count;
    demonstrator_list.push_back(entry);
  }
  json["demonstrators"] = demonstrator_list;
  json["grid"] = {{"sigmas", grid_sigmas}, {"alphas", grid_alphas}};
  json["reference_posterior"] = reference_posterior;
  if (!sweep_of.empty()) json["sweep_of"] = sweep_of;  // only bandwidth studies have one
  // Keys of the studies that use them only, so that other configs read back the same.
  if (!prefix_of.empty()) json["prefix_of"] = prefix_of;
  if (closed_loop_seeds) json["closed_loop"] = {{"seeds", *closed_loop_seeds}};
  if (identifiability) json["identifiability"] = true;
  return json.dump(2);
}

std::vector<FieldParameters> ExperimentConfig::truths() const {
  if (!theta_sample) return ais;
  std::mt19937_64 generator(theta_sample->seed);
  return continuous_prior().sample(static_cast<std::size_t>(theta_sample->count), generator);
}

UniformPrior ExperimentConfig::continuous_prior() const {
  if (theta_sample) {
    return UniformPrior(theta_sample->sigma_low, theta_sample->sigma_high, theta_sample->alpha_low,
                        theta_sample->alpha_high);
  }
  return GridPrior(grid_sigmas, grid_alphas).hull();
}

bool ExperimentConfig::is_study_layout() const {
  return !theta_sample && demonstrators.size() == 1 && demonstrators.front().kind == "apf";
}

}  // namespace abcirl

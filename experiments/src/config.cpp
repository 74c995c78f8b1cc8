#include <abcirl/abc/scheme.h>
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/format.h>
#include <abcirl/experiments/config.h>
#include <abcirl/experiments/methods.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace abcirl {
namespace {

using Json = nlohmann::json;

constexpr int kMaxNesting = 64;  // JSON nesting levels accepted in a config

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

  std::string key(const std::string& name) const { return path_.empty() ? name : path_ + "." + name; }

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

  double number(const Json& value, const std::string& name, double low, double high,
                bool open_low, const std::string& expected) const {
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

FieldParameters read_parameters(ObjectReader& reader, const std::string& path) {
  const double sigma = reader.number(reader.require("sigma"), path + ".sigma", 0.0,
                                     std::numeric_limits<double>::max(), true,
                                     "a finite number > 0");
  const double alpha =
      reader.number(reader.require("alpha"), path + ".alpha", 0.0, 1.0, false, "a number in [0, 1]");
  return {sigma, alpha};
}

}  // namespace

ExperimentConfig parse_experiment_config(const std::string& text, const std::string& source) {
  register_all_methods();
  Json root;
  try {
    // A config is three levels deep. Refusing deep nesting bounds the recursion of dump(), which
    // error messages use to show a bad value: a 300000-deep array overflowed the stack.
    root = Json::parse(text, [&source](int depth, Json::parse_event_t, Json&) {
      if (depth > kMaxNesting) {
        throw InputError(source + ": invalid JSON: nested deeper than " +
                         std::to_string(kMaxNesting) + " levels: expected a config (3 levels)");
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
  ExperimentConfig config;
  ObjectReader top(root, "", source);
  config.name = top.string(top.require("name"), "name");
  if (config.name.empty() || config.name.find_first_of("/\\,. ") != std::string::npos) {
    top.fail("name", root["name"], "a non-empty name without '/', ',', '.' or spaces");
  }
  if (const Json* value = top.find("description")) config.description = top.string(*value, "description");

  const Json& ais = top.array(top.require("ais"), "ais", false);
  for (std::size_t k = 0; k < ais.size(); ++k) {
    const std::string path = "ais[" + std::to_string(k) + "]";
    ObjectReader ai(ais[k], path, source);
    config.ais.push_back(read_parameters(ai, path));
    ai.finish();
  }
  const Json& sets = top.array(top.require("obstacle_sets"), "obstacle_sets", false);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    config.obstacle_sets.push_back(static_cast<std::uint64_t>(
        top.integer(sets[k], "obstacle_sets[" + std::to_string(k) + "]", 0,
                    std::numeric_limits<long long>::max(), "an integer seed >= 0")));
  }
  config.world.max_transitions = static_cast<int>(
      top.integer(top.require("max_transitions"), "max_transitions", 1, 10000000,
                  "an integer N > 0"));
  if (const Json* value = top.find("obstacle_count")) {
    config.world.obstacles.count =
        static_cast<int>(top.integer(*value, "obstacle_count", 1, 100000, "an integer > 0"));
  }
  if (const Json* value = top.find("secondary"); value && !value->is_null()) {
    ObjectReader secondary(*value, "secondary", source);
    SecondaryConfig parsed;
    parsed.alpha = secondary.number(secondary.require("alpha"), "secondary.alpha", 0.0, 1.0,
                                    false, "a number in [0, 1]");
    if (const Json* d = secondary.find("trigger_distance")) {
      parsed.switching.trigger_distance =
          secondary.number(*d, "secondary.trigger_distance", 0.0,
                           std::numeric_limits<double>::max(), true, "a finite number > 0");
    }
    if (const Json* n = secondary.find("engaged_steps")) {
      parsed.switching.engaged_steps = static_cast<int>(
          secondary.integer(*n, "secondary.engaged_steps", 1, 1000000, "an integer > 0"));
    }
    secondary.finish();
    config.secondary = parsed;
  }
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
      config.snapshot_steps.insert(static_cast<int>(
          top.integer(list[k], "snapshot_steps[" + std::to_string(k) + "]", 0,
                      std::numeric_limits<int>::max(), "an integer step index >= 0")));
    }
  }
  top.finish();
  return config;
}

ExperimentConfig read_experiment_config(const std::filesystem::path& path) {
  return parse_experiment_config(read_file(path), path.string());
}

std::string ExperimentConfig::canonical_json() const {
  Json json;
  json["name"] = name;
  json["description"] = description;
  Json ai_list = Json::array();
  for (const FieldParameters& ai : ais) ai_list.push_back({{"sigma", ai.sigma}, {"alpha", ai.alpha}});
  json["ais"] = ai_list;
  json["obstacle_sets"] = obstacle_sets;
  json["max_transitions"] = world.max_transitions;
  json["obstacle_count"] = world.obstacles.count;
  if (secondary) {
    json["secondary"] = {{"alpha", secondary->alpha},
                         {"trigger_distance", secondary->switching.trigger_distance},
                         {"engaged_steps", secondary->switching.engaged_steps}};
  } else {
    json["secondary"] = nullptr;
  }
  json["methods"] = method_labels(methods);
  json["pooled_mle"] = pooled_mle;
  json["field_evaluation"] = field_evaluation;
  json["snapshot_steps"] = snapshot_steps;
  return json.dump(2);
}

}  // namespace abcirl

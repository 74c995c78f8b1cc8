#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/experiments/config.h>

namespace abcirl {
namespace {

using ::testing::HasSubstr;

const char* const kValid = R"({
  "name": "small",
  "ais": [{"sigma": 0.55, "alpha": 0.72}],
  "obstacle_sets": [1, 2],
  "max_transitions": 50,
  "secondary": {"alpha": 1.0}
})";

std::string with(const std::string& from, const std::string& to) {
  return testing::replace_first(kValid, from, to);
}

void expect_error(const std::string& text, const std::vector<std::string>& parts) {
  SCOPED_TRACE("config:\n" + text);
  const std::string message =
      testing::input_error_of([&] { parse_experiment_config(text, "cfg.json"); });
  for (const std::string& part : parts) EXPECT_THAT(message, HasSubstr(part));
}

// A config says its kind; the kind is read, never guessed from the grid, and one that does not
// fit the config is refused with the key and value.
TEST(Config, KindIsReadAndChecked) {
  EXPECT_EQ(parse_experiment_config(kValid, "cfg.json").kind, "experiment");
  const ExperimentConfig other = parse_experiment_config(
      with(R"("name": "small",)", R"("name": "small", "kind": "sensitivity",)"), "cfg.json");
  EXPECT_EQ(other.kind, "sensitivity");
  EXPECT_THAT(other.canonical_json(), HasSubstr(R"("kind": "sensitivity")"));
  EXPECT_EQ(parse_experiment_config(other.canonical_json(), "x").kind, "sensitivity");
  expect_error(with(R"("name": "small",)", R"("name": "small", "kind": "study",)"),
               {"cfg.json", "'kind' = \"study\"", "\"sensitivity\""});
  expect_error(with(R"("name": "small",)", R"("name": "small", "kind": "calibration",)"),
               {"'kind' = \"calibration\"", "theta_sample"});
  expect_error(with(R"("name": "small",)", R"("name": "small", "kind": "switching",)"),
               {"'kind' = \"switching\"", "hazard"});
}

// Every config of the repository names its kind and pins its methods, so that a newly
// registered method changes no config's results until a config names it (docs/extending.md).
TEST(Config, EveryShippedConfigNamesItsKindAndPinsItsMethods) {
  const std::filesystem::path folder =
      std::filesystem::path(ABCIRL_SOURCE_DIR) / "experiments" / "configs";
  int configs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    const std::string text = read_file(entry.path());
    EXPECT_THAT(text, HasSubstr(R"("kind": )"));
    EXPECT_THAT(text, HasSubstr(R"("methods": )"));
    (void)read_experiment_config(entry.path());
    ++configs;
  }
  EXPECT_GT(configs, 3);
}

TEST(Config, TheStudysConfigsParse) {
  for (int k = 1; k <= 3; ++k) {
    const ExperimentConfig config =
        read_experiment_config(std::filesystem::path(ABCIRL_SOURCE_DIR) / "experiments" /
                               "configs" / ("experiment" + std::to_string(k) + ".json"));
    EXPECT_EQ(config.ais.size(), 4u);
    EXPECT_EQ(config.obstacle_sets.size(), 10u);
    EXPECT_EQ(config.world.max_transitions, 2000);
    EXPECT_EQ(config.secondary.has_value(), k > 1);
    // The study pins its methods: registering another leaves it unchanged.
    EXPECT_EQ(
        method_labels(config.methods),
        (std::vector<std::string>{"grid/exponential:gamma=10", "grid/gaussian",
                                  "grid/gaussian-variance", "windowed:w=5/exponential:gamma=10",
                                  "windowed:w=5/gaussian", "windowed:w=5/gaussian-variance",
                                  "fitted-exponential:first=50:growth=4", "likelihood"}));
  }
}

TEST(Config, DefaultsAreFilledInAndCanonical) {
  const ExperimentConfig config = parse_experiment_config(kValid, "cfg.json");
  EXPECT_EQ(config.secondary->switching.trigger_distance, 1.0);
  EXPECT_EQ(config.secondary->switching.engaged_steps, 10);
  EXPECT_EQ(config.methods.front().label(), "grid/exponential:gamma=10");
  EXPECT_EQ(config.canonical_json(), parse_experiment_config(kValid, "x").canonical_json());
}

// The stochastic takeover rule (docs/model.md 3) and the switching fit's models: parsed, and a
// key of the other rule, a bad dwell or an unknown model refused with the key and value.
TEST(Config, HazardRuleAndSwitchingModels) {
  const ExperimentConfig config = parse_experiment_config(
      with(R"("secondary": {"alpha": 1.0})",
           R"("secondary": {"alpha": 0.9, "rule": "hazard", "trigger_distance": 0.8,
               "hazard": 0.5, "dwell": [6, 25], "seed": 3},
               "switching": {"models": ["fixed", "negative-binomial"], "ablations": true},
               "kind": "switching")"),
      "cfg.json");
  const SwitchingOptions& rule = config.secondary->switching;
  EXPECT_EQ(rule.rule, TakeoverRule::kHazard);
  EXPECT_EQ(rule.hazard, 0.5);
  EXPECT_EQ(rule.dwell_min, 6);
  EXPECT_EQ(rule.dwell_max, 25);
  EXPECT_EQ(rule.seed, 3u);
  EXPECT_EQ(config.switching.models,
            (std::vector<TakeoverModel>{TakeoverModel::kFixed, TakeoverModel::kNegativeBinomial}));
  EXPECT_TRUE(config.switching.ablations);
  // The study's rule writes its canonical JSON as before (its configs keep their fingerprints).
  EXPECT_EQ(parse_experiment_config(kValid, "x").canonical_json().find("rule"), std::string::npos);
  expect_error(with(R"("alpha": 1.0})", R"("alpha": 1.0, "rule": "hazard", "engaged_steps": 4})"),
               {"secondary.engaged_steps", "4", "no such key"});
  expect_error(with(R"("alpha": 1.0})", R"("alpha": 1.0, "hazard": 0.5})"),
               {"secondary.hazard", "no such key"});
  expect_error(with(R"("alpha": 1.0})", R"("alpha": 1.0, "rule": "hazard", "dwell": [9, 3]})"),
               {"secondary.dwell", "3", "min <= max"});
  expect_error(with(R"("alpha": 1.0})", R"("alpha": 1.0, "rule": "sometimes"})"),
               {"secondary.rule", "sometimes"});
  expect_error(with(R"("alpha": 1.0})", R"("alpha": 1.0}, "switching": {"models": ["hmm"]})"),
               {"switching.models[0]", "hmm"});
  expect_error(
      with(R"("alpha": 1.0})", R"("alpha": 1.0}, "switching": {"models": ["fixed", "fixed"]})"),
      {"switching.models[1]", "not listed before"});
}

// A config's canonical JSON (what the sidecar records and the fingerprint hashes) reads back
// as the same config, for every committed config: the truths from "ais" and from
// "theta_sample" alike.
TEST(Config, CanonicalJsonReadsBackAsTheSameConfig) {
  const std::filesystem::path folder =
      std::filesystem::path(ABCIRL_SOURCE_DIR) / "experiments" / "configs";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".json") continue;
    const std::string canonical = read_experiment_config(entry.path()).canonical_json();
    EXPECT_EQ(parse_experiment_config(canonical, "canonical.json").canonical_json(), canonical)
        << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

TEST(Config, TheStudysRunLengthAndBehaviourKeysParseAndReadBack) {
  const std::filesystem::path folder =
      std::filesystem::path(ABCIRL_SOURCE_DIR) / "experiments" / "configs";
  const ExperimentConfig study = read_experiment_config(folder / "experiment1.json");
  EXPECT_TRUE(study.identifiability);
  EXPECT_EQ(study.closed_loop_seeds, 20);
  // Experiments 2 and 3 check the RL controllers only (the fitted secondary takes over).
  for (const char* name : {"experiment2.json", "experiment3.json"}) {
    EXPECT_EQ(read_experiment_config(folder / name).closed_loop_seeds, 0) << name;
  }
  for (const int n : {100, 400}) {
    const ExperimentConfig prefix =
        read_experiment_config(folder / ("prefix" + std::to_string(n) + "-experiment1.json"));
    EXPECT_EQ(prefix.prefix_of, "experiment1");
    EXPECT_EQ(prefix.world.max_transitions, n);
    // The same runs as the study's, cut at N: the same AIs, sets and methods.
    EXPECT_EQ(prefix.obstacle_sets, study.obstacle_sets);
    EXPECT_EQ(method_labels(prefix.methods), method_labels(study.methods));
    EXPECT_FALSE(prefix.closed_loop_seeds.has_value());
  }
  const ExperimentConfig plain = parse_experiment_config(kValid, "cfg.json");
  EXPECT_FALSE(plain.identifiability);
  EXPECT_THAT(plain.canonical_json(), ::testing::Not(HasSubstr("closed_loop")));
  expect_error(with("\"max_transitions\": 50", "\"max_transitions\": 50, \"closed_loop\": {}"),
               {"missing key", "seeds"});
  expect_error(
      with("\"max_transitions\": 50", "\"max_transitions\": 50, \"closed_loop\": {\"seeds\": -1}"),
      {"'closed_loop.seeds' = -1"});
  expect_error(with("\"max_transitions\": 50", "\"max_transitions\": 50, \"identifiability\": 1"),
               {"'identifiability' = 1", "true or false"});
  expect_error(with("\"max_transitions\": 50", "\"max_transitions\": 50, \"prefix_of\": \"\""),
               {"'prefix_of'", "an experiment name"});
}

TEST(Config, OutOfRangeValuesNameTheKeyAndValue) {
  expect_error(with("\"alpha\": 0.72", "\"alpha\": 1.5"),
               {"cfg.json", "'ais[0].alpha' = 1.5", "[0, 1]"});
  expect_error(with("\"alpha\": 0.72", "\"alpha\": -0.1"), {"'ais[0].alpha' = -0.1"});
  expect_error(with("\"sigma\": 0.55", "\"sigma\": 0"), {"'ais[0].sigma' = 0", "> 0"});
  expect_error(with("\"sigma\": 0.55", "\"sigma\": -1"), {"'ais[0].sigma' = -1"});
  expect_error(with("\"max_transitions\": 50", "\"max_transitions\": 0"),
               {"'max_transitions' = 0", "N in [1, 10000000]"});
  expect_error(with("\"max_transitions\": 50", "\"max_transitions\": -5"), {"-5"});
  expect_error(with("\"max_transitions\": 50", "\"max_transitions\": 2.5"), {"2.5", "integer"});
  expect_error(with("{\"alpha\": 1.0}", "{\"alpha\": 2}"), {"'secondary.alpha' = 2"});
  expect_error(with("[1, 2]", "[]"), {"'obstacle_sets' = []", "non-empty"});
  expect_error(with("[{\"sigma\": 0.55, \"alpha\": 0.72}]", "[]"), {"'ais'"});
}

TEST(Config, UnknownKeysWrongTypesAndMissingKeysAreRefused) {
  expect_error(with("\"name\"", "\"colour\": 3, \"name\""), {"unknown key 'colour'", "3"});
  expect_error(with("{\"alpha\": 1.0}", "{\"alpha\": 1.0, \"steps\": 4}"),
               {"unknown key 'secondary.steps'"});
  expect_error(with("\"sigma\": 0.55", "\"sigma\": \"wide\""), {"'ais[0].sigma' = \"wide\""});
  expect_error(with("\"name\": \"small\",", ""), {"missing key 'name'"});
  expect_error(with("\"max_transitions\": 50",
                    "\"max_transitions\": 50, \"methods\": [\"grid/no-such-kernel\"]"),
               {"methods[0]", "'no-such-kernel'"});
}

TEST(Config, BadJsonNamesTheLineAndColumn) {
  expect_error("{\n  \"name\": \"x\",\n  \"ais\": [\n}", {"cfg.json:4:1", "invalid JSON"});
  expect_error("", {"cfg.json:1:1", "invalid JSON"});
}

TEST(Config, AMissingFileIsAnInputError) {
  EXPECT_THROW(read_experiment_config("/nonexistent/experiment.json"), InputError);
}

}  // namespace
}  // namespace abcirl

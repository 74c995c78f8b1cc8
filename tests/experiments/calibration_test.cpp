#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/evaluation/calibration.h>
#include <abcirl/experiments/commands.h>
#include <abcirl/results/experiment_table.h>
#include <abcirl/results/verified_files.h>

namespace abcirl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const char* const kSample = R"({
  "name": "cal",
  "kind": "calibration",
  "theta_sample": {"prior": {"sigma": [0.3, 1.2], "alpha": [0.2, 0.9]}, "count": 4, "seed": 5},
  "demonstrators": [{"kind": "apf"}, {"kind": "lmdp", "beta": 800, "seed": 2}],
  "obstacle_sets": [1, 2],
  "max_transitions": 60,
  "methods": ["grid/exponential", "smc:particles=30/exponential", "likelihood"],
  "reference_posterior": true
})";

void expect_error(const std::string& text, const std::vector<std::string>& parts) {
  SCOPED_TRACE("config:\n" + text);
  const std::string message =
      testing::input_error_of([&] { parse_experiment_config(text, "cfg.json"); });
  for (const std::string& part : parts) EXPECT_THAT(message, HasSubstr(part));
}

std::string with(const std::string& from, const std::string& to) {
  return testing::replace_first(kSample, from, to);
}

TEST(CalibrationConfig, TheCommittedConfigDrawsAtLeastAHundredTruthsFromItsPrior) {
  const ExperimentConfig config = read_experiment_config(
      fs::path(ABCIRL_SOURCE_DIR) / "experiments" / "configs" / "calibration.json");
  ASSERT_TRUE(config.theta_sample.has_value());
  const std::vector<FieldParameters> truths = config.truths();
  EXPECT_GE(truths.size(), 100u);
  const UniformPrior prior = config.continuous_prior();
  for (const FieldParameters& theta : truths) EXPECT_TRUE(prior.contains(theta));
  ASSERT_EQ(config.demonstrators.size(), 3u);
  EXPECT_EQ(config.demonstrators[1].kind, "lmdp");
  EXPECT_EQ(config.demonstrators[2].kind, "rl");
  ASSERT_TRUE(config.demonstrators[2].count.has_value());
  // One set per draw; the RL demonstrator runs the first `count` draws only.
  EXPECT_EQ(experiment_tasks(config).size(),
            2 * truths.size() + static_cast<std::size_t>(*config.demonstrators[2].count));
  EXPECT_EQ(config.truths().front().sigma, truths.front().sigma);  // seeded
}

TEST(CalibrationConfig, FineGridConfigsCarryTheirGridIntoTheSidecarText) {
  const ExperimentConfig config = read_experiment_config(
      fs::path(ABCIRL_SOURCE_DIR) / "experiments" / "configs" / "fine-grid-experiment1.json");
  EXPECT_EQ(config.grid_sigmas.size(), 30u);
  EXPECT_EQ(config.grid_alphas.size(), 20u);
  EXPECT_DOUBLE_EQ(config.grid_alphas.back(), 1.0);
  EXPECT_THAT(config.canonical_json(), HasSubstr("\"grid\""));
  // The study's configs record the study's grid.
  const ExperimentConfig study = read_experiment_config(
      fs::path(ABCIRL_SOURCE_DIR) / "experiments" / "configs" / "experiment1.json");
  EXPECT_EQ(study.grid_sigmas, GridPrior::study_grid().sigmas());
  EXPECT_EQ(study.grid_alphas, GridPrior::study_grid().alphas());
}

TEST(CalibrationConfig, BadSamplesDemonstratorsAndGridsAreRefusedWithTheKey) {
  expect_error(with("\"count\": 4", "\"count\": 0"), {"'theta_sample.count' = 0"});
  expect_error(with("[0.3, 1.2]", "[1.2, 0.3]"), {"'theta_sample.prior.sigma'", "low < high"});
  expect_error(with("[0.2, 0.9]", "[0.2, 1.9]"), {"'theta_sample.prior.alpha[1]' = 1.9"});
  expect_error(with("\"kind\": \"lmdp\"", "\"kind\": \"human\""),
               {"'demonstrators[1].kind' = \"human\"", "\"apf\", \"lmdp\" or \"rl\""});
  expect_error(with("{\"kind\": \"apf\"}", "{\"kind\": \"rl\", \"count\": 5}"),
               {"'demonstrators[0].count' = 5", "at most the number of truths (4)"});
  expect_error(with("{\"kind\": \"apf\"}", "{\"kind\": \"rl\", \"count\": 0}"),
               {"'demonstrators[0].count' = 0"});
  expect_error(with("\"beta\": 800", "\"beta\": -1"), {"'demonstrators[1].beta' = -1"});
  expect_error(with("{\"kind\": \"apf\"}", "{\"kind\": \"apf\", \"beta\": 3}"),
               {"unknown key 'demonstrators[0].beta'"});
  expect_error(
      with("\"name\": \"cal\",", "\"name\": \"cal\", \"ais\": [{\"sigma\": 1, \"alpha\": 0.5}],"),
      {"'theta_sample'", "not both"});
  expect_error(
      with("\"max_transitions\": 60",
           "\"max_transitions\": 60, \"grid\": {\"sigmas\": [0.1, 0.1], \"alphas\": [0.5]}"),
      {"'grid.sigmas[1]' = 0.1", "ascending"});
  expect_error(
      with("\"max_transitions\": 60", "\"max_transitions\": 60, \"secondary\": {\"alpha\": 1.0}"),
      {"'demonstrators[1].kind'", "secondary"});
  expect_error(with("\"reference_posterior\": true", "\"reference_posterior\": 1"),
               {"'reference_posterior' = 1"});
  // An LMDP demonstrator's beta is fixed or drawn from a prior, not both.
  expect_error(with("\"beta\": 800", "\"beta\": 800, \"beta_prior\": [10, 100]"),
               {"beta_prior", "either beta or beta_prior"});
  expect_error(with("\"beta\": 800", "\"beta_prior\": [100, 10]"), {"beta_prior"});
  expect_error(with("\"beta\": 800", "\"beta_prior\": [0, 10]"), {"beta_prior"});
}

TEST(Calibration, ARunWritesEveryMethodsCalibrationAndTheSameBytesOnTwoThreads) {
  testing::TemporaryFolder folder;
  const ExperimentConfig config = parse_experiment_config(kSample, "cal.json");
  ExecutionOptions one;
  ExecutionOptions two;
  two.threads = 2;
  run_experiment(config, folder.path() / "one", {}, one);
  run_experiment(config, folder.path() / "two", {}, two);
  const fs::path first = folder.path() / "one" / "cal";
  const fs::path second = folder.path() / "two" / "cal";
  for (const char* table : {"calibration", "estimates"}) {
    EXPECT_EQ(experiment_table_text(first, table), experiment_table_text(second, table)) << table;
  }
  EXPECT_TRUE(fs::exists(folder.path() / "one/cal/runs/lmdp-draw004-set02/run.json"));
  const std::vector<CalibrationRecord> records =
      read_calibration_table(read_run_tables(first, "calibration.csv"));
  // 8 runs x (grid, smc, likelihood, mle, mle-robust, reference), and apf-exact on the 4 APF
  // runs.
  ASSERT_EQ(records.size(), 52u);
  std::map<std::string, int> per_method;
  int laplace_checks = 0;
  for (const CalibrationRecord& record : records) {
    ++per_method[record.row.posterior];
    const CalibrationRow& row = record.row;
    SCOPED_TRACE(record.ai + " " + row.method);
    // One truth level gives the coverage at every level, the 50% and 90% columns included.
    if (row.truth_level.exists()) {
      EXPECT_GE(row.truth_level.value, 0.0);
      EXPECT_LE(row.truth_level.value, 1.0);
      EXPECT_EQ(row.covered50.value, row.truth_level.value < 0.5 ? 1.0 : 0.0);
      EXPECT_EQ(row.covered90.value, row.truth_level.value < 0.9 ? 1.0 : 0.0);
    }
    // Product posteriors carry their tempered levels; at temperature 1 the untempered one.
    if (row.posterior == "product") {
      for (const Measured& level : row.tempered_level) EXPECT_TRUE(level.exists());
      EXPECT_NEAR(row.tempered_level[static_cast<std::size_t>(-kFirstTemperatureExponent)].value,
                  row.truth_level.value, 1e-9);
    } else {
      EXPECT_FALSE(row.tempered_level.front().exists());
    }
    // Distances from apf-exact on APF runs whose set is not empty, else from the reference.
    if (row.w1_sigma.exists()) {
      EXPECT_TRUE(row.against == "reference" || row.against == "apf-exact") << row.against;
      if (record.ai.rfind("lmdp", 0) == 0) {
        EXPECT_EQ(row.against, "reference");
      }
    }
    if (row.laplace.total_variation.exists()) {
      ++laplace_checks;
      EXPECT_EQ(row.method, "reference");
      EXPECT_EQ(record.ai.rfind("lmdp", 0), 0u);
      EXPECT_GE(row.laplace.total_variation.value, 0.0);
      EXPECT_LT(row.laplace.total_variation.value, 0.2);
    }
    EXPECT_GE(record.row.truth.sigma, 0.3);
    EXPECT_LE(record.row.truth.alpha, 0.9);
    if (record.row.covered50.exists() && record.row.covered90.exists()) {
      EXPECT_LE(record.row.covered50.value, record.row.covered90.value) << record.row.method;
    }
    if (record.row.method != "reference" && record.row.kl.exists()) {
      EXPECT_GE(record.row.kl.value, 0.0);
    }
  }
  EXPECT_EQ(laplace_checks, 4);  // the LMDP draws 1-4, all within the first ten
  EXPECT_EQ(per_method["exact-apf"], 4);
  EXPECT_EQ(per_method["particles"], 8);
  EXPECT_EQ(per_method["exact"], 8);
  EXPECT_EQ(per_method["product"], 16);
  EXPECT_EQ(per_method["wald"], 16);
  const std::string sidecar = read_file(folder.path() / "one" / "cal" / "experiment.json");
  EXPECT_THAT(sidecar, HasSubstr("\"kind\": \"calibration\""));
  EXPECT_THAT(sidecar, HasSubstr("\"theta_sample\""));
}

}  // namespace
}  // namespace abcirl

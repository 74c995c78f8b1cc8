#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "lmdp_samples.h"
#include "support/test_support.h"
#include "switching_samples.h"
#include <abcirl/controllers/apf_controller.h>
#include <abcirl/controllers/switching_controller.h>
#include <abcirl/core/error.h>
#include <abcirl/switching/attribution.h>
#include <abcirl/switching/switching_fit.h>
#include <abcirl/switching/weighted_lmdp.h>
#include <abcirl/world/obstacles.h>
#include <abcirl/world/simulation.h>

namespace abcirl {
namespace {

using testing::LmdpController;

const LmdpController kPrimary{{0.55, 0.72}, 5000.0};
const LmdpController kSecondary{{0.55, 0.15}, 5000.0};
// Like the study's Experiment 2 secondary: repulsion only, so distinct also far from obstacles.
const LmdpController kRepulsiveSecondary{{0.55, 0.95}, 5000.0};

ChainParameters engaged_chain(double onset) {
  ChainParameters chain;
  chain.model = DwellModel::kEngaged;
  chain.dwell = 10;
  chain.onset = onset;
  return chain;
}

// The sampled chain ignores obstacles, so the fits here use no trigger; the headings are the
// LMDP's own, so its emissions are the right model.
SwitchingFitOptions untriggered() {
  SwitchingFitOptions options;
  options.trigger_distance = 0.0;
  options.emissions = SwitchingEmissions::kLmdp;
  return options;
}

struct Sample {
  Trajectory trajectory;
  SwitchingEvidence evidence;
};

Sample make_sample(const LmdpController& secondary, std::uint64_t seed) {
  Sample s;
  const Trajectory& run = testing::ai1_run();
  s.trajectory = testing::sample_switching(run, std::min(run.size(), 2000), kPrimary, secondary,
                                           engaged_chain(0.03), seed);
  s.evidence = testing::grid_evidence(s.trajectory);
  return s;
}

const Sample& switching_sample() {
  static const Sample sample = make_sample(kSecondary, 11);
  return sample;
}

const Sample& repulsive_sample() {
  static const Sample sample = make_sample(kRepulsiveSecondary, 13);
  return sample;
}

void print(const char* name, const SwitchingResult& r, const std::vector<bool>& truth) {
  const SegmentationScore score = score_segmentation(r.segmentation, truth);
  std::printf(
      "%s: auroc %.4f f1 %.4f onset error %.2f (true %d, predicted %d); primary %.2f %.3f %.0f, "
      "secondary %.2f %.3f %.0f, single %.2f %.3f %.0f, onset %.4f; bic %.1f vs %.1f\n",
      name, auroc(r.p_secondary, truth), score.f1, score.onset_error, score.true_onsets,
      score.predicted_onsets, r.primary.sigma, r.primary.alpha, r.primary.beta, r.secondary.sigma,
      r.secondary.alpha, r.secondary.beta, r.single.sigma, r.single.alpha, r.single.beta,
      r.chain.onset, r.bic, r.single_bic);
  for (const RuleFit& rule : r.rules) {
    const DwellSummary d = summarize_dwell(rule.dwell);
    std::printf(
        "  rule %s: ll %.1f bic %.1f cells %d/%d gamma %g, dwell mean %.1f sd %.1f [%d, %d], "
        "hazard %.2f %+.2f d\n",
        std::string(to_string(rule.model)).c_str(), rule.log_likelihood, rule.bic,
        rule.primary.cell, rule.secondary.cell, rule.primary.gamma, d.mean, d.sd, d.q10, d.q90,
        rule.hazard.intercept, rule.hazard.slope);
  }
}

// The Bayes bound: forward-backward with the true thetas and chain.
struct Oracle {
  double auroc;
  double f1;
};
Oracle oracle(const Trajectory& trajectory, const LmdpController& second,
              const ChainParameters& chain) {
  const WeightedLmdpSteps primary(trajectory, kPrimary.theta.sigma);
  const WeightedLmdpSteps secondary(trajectory, second.theta.sigma);
  LogEmissions emissions(trajectory.size(), 2);
  emissions.col(0) = primary.log_probabilities(lmdp_weights(kPrimary.theta.alpha, kPrimary.beta));
  emissions.col(1) = secondary.log_probabilities(lmdp_weights(second.theta.alpha, second.beta));
  const std::vector<bool> truth = testing::true_labels(trajectory);
  return {auroc(forward_backward(emissions, chain).secondary, truth),
          score_segmentation(viterbi(emissions, chain), truth).f1};
}

TEST(FitSwitching, RecoversSegmentationAndThetasOfTheEngagedModel) {
  const Sample& sample = switching_sample();
  const std::vector<bool> truth = testing::true_labels(sample.trajectory);
  // The controllers differ little far from obstacles, so even the true parameters recover the
  // labels only partly: the fit is held to that bound.
  const Oracle bound = oracle(sample.trajectory, kSecondary, engaged_chain(0.03));
  std::printf("oracle: auroc %.4f f1 %.4f\n", bound.auroc, bound.f1);
  const SwitchingResult result = fit_switching(sample.evidence, untriggered());
  print("engaged/lmdp", result, truth);
  const SegmentationScore score = score_segmentation(result.segmentation, truth);
  EXPECT_GT(auroc(result.p_secondary, truth), bound.auroc - 0.01);
  EXPECT_GT(score.f1, bound.f1 - 0.05);
  EXPECT_EQ(result.primary.sigma, 0.55);
  EXPECT_TRUE(testing::near(result.primary.alpha, kPrimary.theta.alpha, 0.03));
  EXPECT_TRUE(testing::near(result.secondary.alpha, kSecondary.theta.alpha, 0.05));
  EXPECT_TRUE(testing::near(result.primary.beta, kPrimary.beta, 0.0, 0.25));
  EXPECT_TRUE(testing::near(result.secondary.beta, kSecondary.beta, 0.0, 0.35));
  EXPECT_TRUE(testing::near(result.chain.onset, 0.03, 0.01));
  EXPECT_TRUE(result.prefers_two());
}

TEST(FitSwitching, FindsTheSwitchesOfDistinctControllers) {
  const Sample& sample = repulsive_sample();
  const std::vector<bool> truth = testing::true_labels(sample.trajectory);
  const Oracle bound = oracle(sample.trajectory, kRepulsiveSecondary, engaged_chain(0.03));
  std::printf("oracle: auroc %.4f f1 %.4f\n", bound.auroc, bound.f1);
  const SwitchingResult result = fit_switching(sample.evidence, untriggered());
  print("engaged/lmdp", result, truth);
  const SegmentationScore score = score_segmentation(result.segmentation, truth);
  EXPECT_GT(auroc(result.p_secondary, truth), 0.98);
  EXPECT_GT(auroc(result.p_secondary, truth), bound.auroc - 0.005);
  EXPECT_GT(score.f1, bound.f1 - 0.03);
  EXPECT_LT(score.onset_error, 3.0);
  EXPECT_TRUE(testing::near(result.secondary.alpha, kRepulsiveSecondary.theta.alpha, 0.03));
  EXPECT_TRUE(testing::near(result.secondary.beta, kRepulsiveSecondary.beta, 0.0, 0.35));
}

// The HMM does not know the dwell of 10, so it is held to a looser bound.
TEST(FitSwitching, HmmDwellAlsoFindsTheSwitches) {
  const Sample& sample = repulsive_sample();
  const std::vector<bool> truth = testing::true_labels(sample.trajectory);
  const Oracle bound = oracle(sample.trajectory, kRepulsiveSecondary, engaged_chain(0.03));
  SwitchingFitOptions hmm = untriggered();
  hmm.dwell_model = DwellModel::kHmm;
  const SwitchingResult by_hmm = fit_switching(sample.evidence, hmm);
  print("hmm/lmdp", by_hmm, truth);
  EXPECT_GT(auroc(by_hmm.p_secondary, truth), bound.auroc - 0.03);
  EXPECT_GT(score_segmentation(by_hmm.segmentation, truth).f1, bound.f1 - 0.12);
  EXPECT_GT(by_hmm.chain.release, 0.05);  // about 1 / dwell
  EXPECT_LT(by_hmm.chain.release, 0.2);
}

// A simulated study run (docs/model.md 3, Experiment 2, AI 1, obstacle set 1): APF controllers,
// not LMDPs, switching by the study's rule; the default options (kernel emissions, trigger).
Trajectory study_run(bool with_secondary) {
  const FieldParameters primary{0.55, 0.72};
  if (!with_secondary) {
    ApfController controller(primary);
    return simulate(WorldOptions{}, generate_obstacle_set(1), controller);
  }
  SwitchingController controller(primary, {0.55, 1.0}, SwitchingOptions{});
  return simulate(WorldOptions{}, generate_obstacle_set(1), controller);
}

TEST(FitSwitching, DefaultOptionsFindTheStudysSwitches) {
  const Trajectory run = study_run(true);
  const std::vector<bool> truth = testing::true_labels(run);
  const SwitchingResult result = fit_switching(testing::grid_evidence(run), SwitchingFitOptions{});
  print("study run", result, truth);
  const SegmentationScore score = score_segmentation(result.segmentation, truth);
  EXPECT_GT(auroc(result.p_secondary, truth), 0.99);
  EXPECT_GT(score.f1, 0.95);
  EXPECT_LT(score.onset_error, 1.0);
  EXPECT_TRUE(result.prefers_two());
  EXPECT_EQ(result.primary.sigma, 0.55);
  EXPECT_TRUE(testing::near(result.primary.alpha, 0.72, 0.05));
  EXPECT_TRUE(testing::near(result.secondary.alpha, 1.0, 0.05));
}

// The study's configs fit the fixed rule alone (its rule is part of the design): on a
// single-controller run it invents no takeover. (A learned rule can: docs/switching.md.)
TEST(FitSwitching, FixedRuleInventsNoSwitchesInASingleControllerRun) {
  const Trajectory run = study_run(false);
  SwitchingFitOptions fixed;
  fixed.models = {TakeoverModel::kFixed};
  const SwitchingResult result = fit_switching(testing::grid_evidence(run), fixed);
  print("single-controller study run", result, testing::true_labels(run));
  EXPECT_FALSE(result.prefers_two());
  EXPECT_EQ(std::count(result.segmentation.begin(), result.segmentation.end(), true), 0);
  EXPECT_LT(result.p_secondary.mean(), 0.01);
}

TEST(FitSwitching, OneControllerDataIsExplainedByOneController) {
  const Trajectory& run = testing::ai1_run();
  const Trajectory alone = testing::sample_switching(run, std::min(run.size(), 2000), kPrimary,
                                                     kSecondary, engaged_chain(0.0), 12);
  const SwitchingEvidence evidence = testing::grid_evidence(alone);
  const SwitchingResult result = fit_switching(evidence, untriggered());
  print("one controller", result, testing::true_labels(alone));
  EXPECT_FALSE(result.prefers_two());
  EXPECT_TRUE(testing::near(result.single.alpha, kPrimary.theta.alpha, 0.03));
}

TEST(FitSwitching, NeverReadsTheControllerLabels) {
  const Trajectory run = study_run(true);
  for (const bool lmdp : {false, true}) {
    SwitchingFitOptions options;
    if (lmdp) options.emissions = SwitchingEmissions::kLmdp;
    Trajectory scrambled = run;
    for (std::size_t t = 0; t < scrambled.transitions.size(); ++t) {
      scrambled.transitions[t].controller =
          (t * 2654435761u) % 3 == 0 ? ControllerRole::kSecondary : ControllerRole::kPrimary;
    }
    const SwitchingResult a = fit_switching(testing::grid_evidence(run), options);
    const SwitchingResult b = fit_switching(testing::grid_evidence(scrambled), options);
    EXPECT_EQ(a.p_secondary, b.p_secondary);
    EXPECT_EQ(a.segmentation, b.segmentation);
    EXPECT_EQ(a.primary.alpha, b.primary.alpha);
    EXPECT_EQ(a.secondary.beta, b.secondary.beta);
    EXPECT_EQ(a.log_likelihood, b.log_likelihood);
  }
}

// The dwell fitted among candidates: the sample's takeovers last 10 decisions.
TEST(FitSwitching, FitsTheDwellAmongCandidates) {
  const Sample& sample = repulsive_sample();
  SwitchingFitOptions options = untriggered();
  options.emissions = SwitchingEmissions::kKernel;
  options.refine_thetas = false;
  options.dwell_candidates = {5, 10, 15};
  const SwitchingResult result = fit_switching(sample.evidence, options);
  EXPECT_EQ(result.chain.dwell, 10);
  options.dwell_candidates = {0};
  EXPECT_THROW(fit_switching(sample.evidence, options), InputError);
}

}  // namespace
}  // namespace abcirl

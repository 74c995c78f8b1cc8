// The claims of the study in words: what the study says, the evidence abcirl/analysis/claims.h
// judges them on, and the docs/model.md choices that could explain a difference.
#include <optional>

#include <abcirl/analysis/claims.h>
#include <abcirl/analysis/result_groups.h>
#include <abcirl/core/format.h>
#include <abcirl/report/claims.h>
#include <abcirl/report/labels.h>
#include <abcirl/report/markdown.h>

namespace abcirl::report {
namespace {

std::string fixed(double value, int decimals = 3) { return format_fixed(value, decimals); }

std::string out_of(int count, int total) {
  if (total == 0) return "0 of 0";
  return std::to_string(count) + " of " + std::to_string(total) + " (" +
         format_percent(static_cast<double>(count) / total, 0) + ")";
}

std::string ai_name(int ai) { return "AI " + std::to_string(ai); }

std::vector<std::string> names_of(const std::vector<const ExperimentResults*>& experiments) {
  std::vector<std::string> names;
  for (const ExperimentResults* experiment : experiments) names.push_back(experiment->name);
  return names;
}

// "+0.012 [-0.003, 0.020] (n pairs)" for a paired comparison, or "n/a".
std::string interval_text(const std::optional<PairedDifference>& difference, int decimals) {
  if (!difference) return "n/a";
  return format_difference(*difference, decimals) + " (" + std::to_string(difference->pairs) +
         " pairs)";
}

// "+0.012 [-0.003, 0.020] over n runs" for a pooled paired comparison, or "n/a".
std::string difference_text(const std::optional<PairedDifference>& difference, int decimals) {
  if (!difference) return "n/a";
  return format_difference(*difference, decimals) + " over " + std::to_string(difference->pairs) +
         " runs";
}

constexpr const char* kNoKernelPair =
    "No scheme was run with both an exponential and the literal Gaussian kernel.";

// ---- Claim 1 -------------------------------------------------------------------------------

Claim claim_ai2_hardest(const ResultSet& results) {
  Claim claim;
  claim.title = "AI 2 is the hardest to learn";
  claim.study =
      "Section 3.1, Figs. 3-4: \"AI 2 is difficult to learn, showing mostly negative "
      "R^2 values\" for the primary controller; Conclusions: \"AI 2 was difficult to "
      "model in all cases\".";
  const Ai2HardestEvidence evidence = judge_ai2_hardest(results);
  if (!evidence.comparable) {
    claim.finding = "These results have no AI 2 (or only one AI), so there is nothing to compare.";
    return claim;
  }
  std::vector<std::string> per_ai;
  for (const auto& [ai, median] : evidence.median_by_ai) {
    per_ai.push_back(ai_name(ai) + " " + fixed(median));
  }
  std::vector<std::string> versus;
  for (const auto& [ai, difference] : evidence.versus) {
    versus.push_back(ai_name(ai) + " " + interval_text(difference, 3));
  }
  claim.verdict = evidence.verdict;
  if (claim.verdict == Verdict::kPartly && evidence.hardest) {
    claim.qualifier = "hardest, but not negative";
  }
  claim.finding =
      "With the study's methods (" + code_span_list(evidence.methods) + ") and its measure (" +
      code_span(kMainPredictor) +
      " R-squared on the primary controller's steps), AI 2 has the "
      "lowest median of the AIs in " +
      out_of(evidence.lowest, evidence.groups) +
      " experiment x method groups. Medians over all experiments and these methods: " +
      join(per_ai) +
      ". AI 2 minus each other AI (median paired difference, runs paired by "
      "experiment, obstacle set and method, 95% bootstrap interval; threshold for "
      "\"hardest\": every interval below 0): " +
      join(versus) + ". " + out_of(evidence.negative, evidence.runs) +
      " of AI 2's runs have a negative R-squared (the study: mostly negative; threshold: more "
      "than half). With the " +
      code_span("map") + " predictor AI 2 is lowest in " +
      out_of(evidence.map_lowest, evidence.map_groups) + " groups.";
  std::string off_grid;
  if (evidence.off_grid_alpha) {
    off_grid = "AI 2's alpha = " + format_parameter(*evidence.off_grid_alpha) +
               " lies above the grid's largest alpha " + format_parameter(evidence.grid_max_alpha) +
               " (docs/model.md 4), so no cell holds the truth. ";
  }
  claim.explanation =
      off_grid +
      "With alpha near 1 AI 2 barely seeks the goal, so its heading is set by small differences "
      "of the repulsive field that many cells reproduce only roughly. R-squared is computed on "
      "step vectors (docs/model.md 5 [choice]); a negative value then means a prediction worse "
      "than "
      "the mean step. The study's sign pattern may come from its R-squared variant or from "
      "the literal reading of its printed field formula, which docs/model.md 2 replaces by the "
      "Gaussian density.";
  return claim;
}

// ---- Claim 2 -------------------------------------------------------------------------------

Claim claim_exponential_best(const ResultSet& results) {
  Claim claim;
  claim.title = "The Exponential kernel does best overall";
  claim.study =
      "Section 3.1: \"the Exponential 10 kernel seems to provide the best overall "
      "performance\"; for AI 1's secondary controller in Experiment 2 R^2 goes "
      "\"from almost entirely negative with the Gaussian kernel to primarily positive "
      "for the Exponential 10 kernel\".";
  const ExponentialBestEvidence evidence = judge_exponential_best(results);
  if (evidence.schemes.empty()) {
    claim.finding = kNoKernelPair;
    return claim;
  }
  std::vector<std::string> parts;
  for (const KernelComparison& scheme : evidence.schemes) {
    parts.push_back("scheme " + code_span(scheme.scheme) + ", " + code_span(scheme.exponential) +
                    " minus " + code_span(scheme.gaussian) + ": " + code_span(kMainPredictor) +
                    " R-squared (primary) " + difference_text(scheme.r2, 3) +
                    "; out-of-sample log score (all steps) " +
                    difference_text(scheme.log_score, 4) + "; held-out log score " +
                    difference_text(scheme.held_out_log_score, 4));
  }
  std::string example;
  const bool example_fails = evidence.example_checked && !evidence.example_reproduced;
  if (evidence.example_checked) {
    const KernelComparison& first = evidence.schemes.front();
    example =
        " The study's example, AI 1's secondary controller in " + evidence.example_experiment +
        ": positive R-squared in " +
        out_of(evidence.example_gaussian_positive, evidence.example_gaussian_runs) + " runs with " +
        code_span(first.gaussian) + " and " +
        out_of(evidence.example_exponential_positive, evidence.example_exponential_runs) +
        " with " + code_span(first.exponential) +
        (evidence.example_reproduced ? ", as in the study (threshold: more than half)."
                                     : ": the study's contrast (more than half positive with the "
                                       "exponential kernel, fewer than half with the Gaussian) is "
                                       "not seen.");
  }
  claim.verdict = evidence.verdict;
  std::vector<std::string> qualifiers;
  if (!evidence.tied.empty()) qualifiers.push_back("tied in " + join(evidence.tied));
  if (evidence.lost > 0) qualifiers.push_back("worse in " + std::to_string(evidence.lost));
  if (example_fails) qualifiers.push_back("AI 1 secondary example fails");
  claim.qualifier = join(qualifiers, "; ");
  claim.finding =
      "Threshold: the exponential kernel does better when the 95% bootstrap interval of the "
      "median paired difference (exponential minus literal Gaussian, runs paired by "
      "experiment, AI and obstacle set) lies above 0 on both the study's measure and the "
      "out-of-sample log score. The verdict rests on the study's own scheme, " +
      code_span("grid") + ", and its example; any other scheme is an extension, shown beside it. " +
      join(parts, "; ") + "." + example + " On " + code_span("grid") +
      (evidence.study_scheme_won    ? ": better"
       : evidence.study_scheme_lost ? ": worse"
                                    : ": neither better nor worse") +
      "; over all schemes better in " +
      out_of(evidence.won, static_cast<int>(evidence.schemes.size())) + ".";
  std::string reasons;
  if (example_fails && evidence.example_gaussian_positive == 0 &&
      evidence.example_exponential_positive == 0) {
    reasons +=
        "In the study's example neither kernel gives a single positive R-squared, so the "
        "example cannot show the contrast either way. ";
  }
  reasons +=
      "The study's Gaussian kernel is read literally (docs/model.md 4: exp(-d^2/s), s the standard "
      "deviation of the distances, as its eq. 5 is printed).";
  claim.explanation = reasons;
  return claim;
}

// ---- Claim 3 -------------------------------------------------------------------------------

Claim claim_half_variance(const ResultSet& results) {
  Claim claim;
  claim.title = "Experiments 1 and 3 mostly explain more than half the variance";
  claim.study =
      "Conclusions, with Fig. 4: \"Experiments 1 and 3 consistently have greater than "
      "50% of variance explained\".";
  const HalfVarianceEvidence evidence = judge_half_variance(results);
  if (evidence.targets.empty()) {
    claim.finding = "No experiment without a secondary controller or with a goal-seeking one.";
    return claim;
  }
  std::vector<std::string> parts;
  std::vector<const ExperimentResults*> targets;
  for (const HalfVarianceExperiment& target : evidence.targets) {
    targets.push_back(target.experiment);
    std::vector<std::string> weak;
    for (const WeakAi& ai : target.weak) {
      weak.push_back(ai_name(ai.ai) + " (median " + fixed(ai.median) + " [" + fixed(ai.low) + ", " +
                     fixed(ai.high) + "])");
    }
    parts.push_back(
        experiment_title(*target.experiment) + ": " + out_of(target.above, target.runs) +
        " primary runs above 0.5" +
        (weak.empty() ? ", every AI's median above 0.5" : "; at or below 0.5: " + join(weak)) +
        " (" + code_span("map") + ": " + out_of(target.map_above, target.map_runs) + ")");
  }
  std::string contrast;
  for (const HalfVarianceExperiment& other : evidence.others) {
    contrast += " For comparison, " + experiment_title(*other.experiment) + ": " +
                out_of(other.above, other.runs) + ".";
  }
  std::vector<std::string> weak_names;
  for (const int ai : evidence.weak_ais) weak_names.push_back(ai_name(ai));
  claim.verdict = evidence.verdict;
  if (!weak_names.empty()) claim.qualifier = join(weak_names, ", ") + " at or below 0.5";
  claim.finding =
      "Threshold: \"consistently\" means every AI's median above 0.5 in each experiment, "
      "with no fallback to a share of runs (the bracket is the cluster-bootstrap 95% interval "
      "of that median). Experiments without a "
      "secondary controller or with a goal-seeking one (secondary alpha < 0.5): " +
      join(names_of(targets)) + ". " + code_span(kMainPredictor) +
      " R-squared with the study's methods: " + join(parts, "; ") + "." + contrast;
  // The reasons paragraph states only the report's own numbers: the same runs under the
  // `map` predictor, which the finding lists per experiment.
  int map_above = 0, map_runs = 0, above = 0, runs = 0;
  for (const HalfVarianceExperiment& target : evidence.targets) {
    map_above += target.map_above;
    map_runs += target.map_runs;
    above += target.above;
    runs += target.runs;
  }
  if (!weak_names.empty() && map_runs > 0) {
    claim.explanation = "The verdict depends on the predictor: " + out_of(above, runs) +
                        " runs above 0.5 with " + code_span(kMainPredictor) + ", " +
                        out_of(map_above, map_runs) + " with " + code_span("map") + ".";
  }
  return claim;
}

// ---- Claim 4 -------------------------------------------------------------------------------

Claim claim_primary_share(const ResultSet& results) {
  Claim claim;
  claim.title = "The primary controller makes over 90% of the steps";
  claim.study =
      "Section 3.1, Fig. 5: \"the primary controller produces the vast majority of "
      "data (i.e., typically greater than 90%)\", with AI 3 showing \"significantly "
      "greater dispersion\".";
  const PrimaryShareEvidence evidence = judge_primary_share(results);
  if (evidence.experiments.empty()) {
    claim.finding = "No experiment has a secondary controller.";
    return claim;
  }
  std::vector<std::string> parts;
  for (const PrimaryShareExperiment& entry : evidence.experiments) {
    parts.push_back(experiment_title(*entry.experiment) + ": median " +
                    format_percent(entry.median, 1) + ", " + out_of(entry.above, entry.runs) +
                    " runs above 90%, lowest " + format_percent(entry.lowest, 1) +
                    "; widest spread AI " + std::to_string(entry.widest_ai) + " (IQR " +
                    format_fixed(100.0 * entry.widest_iqr, 1) + " points)");
  }
  const int targets = static_cast<int>(evidence.experiments.size());
  claim.verdict = evidence.verdict;
  if (evidence.typical_everywhere && !evidence.dispersion) {
    claim.qualifier =
        "AI 3 widest in " + std::to_string(evidence.ai3_widest) + " of " + std::to_string(targets);
  }
  claim.finding =
      "Thresholds: median share above 90% with most runs above 90%; AI 3 the "
      "widest interquartile range. Share of steps made by the primary controller "
      "(runs.csv): " +
      join(parts, "; ") + ". AI 3 has the widest spread in " +
      out_of(evidence.ai3_widest, targets) + " experiments.";
  claim.explanation =
      evidence.dispersion
          ? std::string()
          : "The spread of the share depends on how often each AI passes within the "
            "trigger distance of an obstacle, which follows from the field (docs/model.md 2 "
            "reading) and the obstacle wrap rule (docs/model.md 1 [choice]); with 10 runs per "
            "AI the interquartile ranges differ by less than their sampling error.";
  return claim;
}

// ---- Claim 5 -------------------------------------------------------------------------------

Claim claim_avoidance_secondary(const ResultSet& results) {
  Claim claim;
  claim.title = "The alpha = 1 secondary controller (Experiment 2) is the hardest";
  claim.study =
      "Sections 3.1 and 4: the secondary controller lowers R^2, \"particularly in "
      "Experiment 2 where R^2 values become negative in many cases\"; a positive "
      "correlation of R^2 with the share of primary control suggests the obstacle-only "
      "secondary is \"much harder to learn\".";
  const AvoidanceSecondaryEvidence evidence = judge_avoidance_secondary(results);
  if (evidence.alpha_one.empty() || evidence.others.empty()) {
    claim.finding =
        "Needs an experiment with an alpha = 1 secondary controller and another "
        "with a different secondary; these results do not have both.";
    return claim;
  }
  std::vector<std::string> medians;
  for (const SecondaryMedians& entry : evidence.medians) {
    medians.push_back(code_span(entry.method) + " " + fixed(entry.alpha_one) + " against " +
                      fixed(entry.others));
  }
  const std::string avoid_names = join(names_of(evidence.alpha_one));
  claim.verdict = evidence.verdict;
  claim.finding =
      "Secondary-controller " + code_span(kMainPredictor) + " R-squared, " + avoid_names +
      " (secondary alpha = 1) against " + join(names_of(evidence.others)) +
      ", pooled medians: " + join(medians) + ": lower in " +
      out_of(evidence.lower, static_cast<int>(evidence.medians.size())) +
      " methods; paired by AI, obstacle set and method, the median difference is " +
      interval_text(evidence.paired, 3) +
      " (threshold for \"hardest\": the 95% bootstrap interval below 0). Negative R-squared: " +
      out_of(evidence.alpha_one_negative, evidence.alpha_one_runs) + " secondary runs against " +
      out_of(evidence.others_negative, evidence.others_runs) +
      ". Pearson correlation of R-squared (all steps) with the primary share is positive in " +
      out_of(evidence.alpha_one_positive, evidence.alpha_one_defined) + " AI x method groups of " +
      avoid_names + " and " + out_of(evidence.others_positive, evidence.others_defined) + " of " +
      join(names_of(evidence.others)) + ".";
  claim.explanation =
      std::string(evidence.secondary_off_grid
                      ? "alpha = 1 lies above the grid's largest alpha " +
                            format_parameter(evidence.grid_max_alpha) +
                            " (docs/model.md 4), so the secondary's truth is off the grid. "
                      : "") +
      "The secondary controller's steps are few (10 per engagement) and all happen next to "
      "obstacles, where the heading depends on the whole repulsive field; the obstacle-only "
      "controller ignores the goal, so every cell with alpha < 1 mixes in a goal pull it "
      "does not have.";
  return claim;
}

// ---- Claim 6 -------------------------------------------------------------------------------

Claim claim_imprecise(const ResultSet& results) {
  Claim claim;
  claim.title = "Posteriors are rarely precise";
  claim.study =
      "Section 3.3, Figs. 8-9: \"the method does not appear to regularly provide "
      "precise answers\" (entropy near its maximum of 7.129 bits).";
  const ImpreciseEvidence evidence = judge_imprecise(results);
  if (evidence.study_count == 0) {
    claim.finding = "No entropy rows.";
    return claim;
  }
  std::vector<std::string> parts;
  for (const MethodEntropy& entry : evidence.methods) {
    parts.push_back(code_span(entry.method) + ": median entropy " + fixed(entry.median_entropy, 2) +
                    " bits, " + format_percent(entry.near_max_share, 1) +
                    " of steps within 0.01 bit "
                    "of the maximum, " +
                    format_percent(entry.precise_share, 1) + " below " +
                    format_fixed(kPreciseBits, 0) + " bits");
  }
  claim.verdict = evidence.verdict;
  claim.finding =
      "Posterior entropy over all steps (entropy.csv; \"precise\" here means at most " +
      format_fixed(kPreciseBits, 0) +
      " bits, as concentrated as a uniform posterior on 16 of 140 cells): " + join(parts, "; ") +
      ". Verdict on the study's methods (" + code_span_list(evidence.study) + "): below " +
      format_fixed(kPreciseBits, 0) + " bits in under 10% of steps for " +
      out_of(evidence.study_imprecise, evidence.study_count) + ".";
  claim.explanation =
      "A step moves the robot 0.13, so the distances d between predicted and observed next "
      "positions lie in [0, 0.26]; with the exponential kernel (gamma = 10, docs/model.md 4) the "
      "weights of two cells then differ by a factor of at most exp(2.6) = 13.5, which keeps the "
      "posterior close to uniform by construction. The literal Gaussian's exponent d^2 / s "
      "(s the standard deviation of the step's distances) is small unless that spread is "
      "tiny, so it too stays near uniform on most steps; the textbook " +
      code_span("gaussian-variance") +
      " divides by 2 s^2, far smaller, and sharpens. "
      "Posteriors are per step (no information shared between steps), as in the study; the " +
      code_span("windowed") + " schemes and the " + code_span("likelihood") +
      " posterior, where present, show how much pooling or a calibrated temperature changes this.";
  return claim;
}

// ---- Claims 7-8 (section 3.2) ----------------------------------------------------------------

Claim claim_eps_zero(const ResultSet& results) {
  Claim claim;
  claim.title = "epsilon = 0 gets far more probability than any other angle";
  claim.study =
      "Section 3.2, Figs. 6-7: \"a value of epsilon = 0 is given far higher "
      "probability in the posterior predictive distributions than other values of "
      "epsilon in all cases\".";
  const EpsilonZeroEvidence evidence = judge_epsilon_zero(results);
  if (evidence.groups == 0) {
    claim.finding = "No epsilon rows.";
    return claim;
  }
  claim.verdict = evidence.verdict;
  claim.finding = "Threshold for \"far more\": P(epsilon = 0) at least " +
                  format_fixed(kFarMore, 0) +
                  " times the next most probable angle's, in every group (reproduced) or in "
                  "most (partly). P(0) is that far ahead in " +
                  out_of(evidence.far_more, evidence.groups) + " and the most probable angle in " +
                  out_of(evidence.mode_zero, evidence.groups) +
                  " experiment x AI x method groups (all steps pooled)" +
                  (!evidence.median_ratio ? std::string(".")
                                          : "; P(0) over the next most probable angle: median " +
                                                fixed(*evidence.median_ratio, 1) + ", lowest " +
                                                fixed(*evidence.lowest_ratio, 1) + ".");
  claim.explanation =
      "Headings are integers (docs/model.md 3 [choice]), so a cell that reproduces the observed "
      "heading exactly lands in the epsilon = 0 bin; with continuous headings the mass would "
      "spread over the first few degrees.";
  return claim;
}

Claim claim_gaussian_opposite(const ResultSet& results) {
  Claim claim;
  claim.title = "The Gaussian kernel puts more probability on large epsilon";
  claim.study =
      "Section 3.2: \"the Gaussian kernel tends to assign higher probability to higher "
      "values of epsilon\", even to nearly opposite moves.";
  const GaussianOppositeEvidence evidence = judge_gaussian_opposite(results);
  if (evidence.schemes.empty()) {
    claim.finding = kNoKernelPair;
    return claim;
  }
  std::vector<std::string> pooled_text, paired_text;
  for (const OppositeMoves& scheme : evidence.schemes) {
    paired_text.push_back(code_span(scheme.gaussian) + " minus " + code_span(scheme.exponential) +
                          " " + interval_text(scheme.paired, 4));
    if (scheme.pooled) {
      pooled_text.push_back(
          code_span(scheme.gaussian) + " " + fixed(scheme.gaussian_pooled.p_gt90, 4) + " against " +
          code_span(scheme.exponential) + " " + fixed(scheme.exponential_pooled.p_gt90, 4) +
          "; mean epsilon " + fixed(scheme.gaussian_pooled.mean, 1) + " against " +
          fixed(scheme.exponential_pooled.mean, 1) + " degrees");
    }
  }
  claim.verdict = evidence.verdict;
  claim.finding =
      "Threshold: the Gaussian's P(epsilon > 90) minus the exponential kernel's, paired by run "
      "(all steps), has a 95% bootstrap interval above 0. Median paired differences: " +
      join(paired_text, "; ") + ". Higher in " + out_of(evidence.higher, evidence.groups) +
      " experiment x AI groups. Pooled over everything: " + join(pooled_text, "; ") + ".";
  claim.explanation =
      "The literal Gaussian (docs/model.md 4) scales d^2 by the spread of the step's distances: "
      "when every cell predicts almost the same step the spread is tiny and the posterior "
      "sharpens on small differences, and when the spread is large it flattens; the "
      "exponential kernel uses a fixed scale. A different reading of eq. 5 changes this "
      "behaviour.";
  return claim;
}

// ---- Claim 9 -------------------------------------------------------------------------------

Claim claim_likelihood_underflow(const ResultSet& results) {
  Claim claim;
  claim.title = "Likelihood IRL fails by arithmetic underflow";
  claim.study =
      "Section 2.3: the likelihood-based IRL of Dvijotham and Todorov (2010) \"produced poor "
      "performance, due seemingly to arithmetic underflow issues\", which is why the study "
      "uses ABC.";
  const LikelihoodUnderflowEvidence evidence = judge_likelihood_underflow(results);
  if (evidence.fits == 0) {
    claim.finding = "No pooled maximum-likelihood fit (`mle`) is in these tables.";
    return claim;
  }
  std::string comparison;
  if (evidence.held_out) {
    comparison =
        " Held-out log score on the primary controller's steps (fit on the first "
        "half of the obstacle sets), `mle` minus " +
        code_span(evidence.compared_method) + ": " + difference_text(evidence.held_out, 3) + ".";
  }
  claim.verdict = evidence.verdict;
  if (evidence.verdict == Verdict::kReproduced) {
    claim.qualifier = "for the product of probabilities; " +
                      std::string(evidence.fails ? "most fits fail" : "not a limit of the method");
  }
  std::string product;
  if (evidence.underflow_steps) {
    product =
        "At the fits' median NLL per step the naive product of the per-step "
        "probabilities falls below the smallest double (e^-744.4) after " +
        std::to_string(*evidence.underflow_steps) + " steps; the longest fitted run has " +
        std::to_string(evidence.longest_steps) + ". ";
  }
  claim.finding =
      "Threshold: reproduced when that product underflows within a fitted run; whether the "
      "method fails is judged apart, by the share of pooled fits (`mle`, primary controller) "
      "with a finite negative log-likelihood (a failure: at most half). " +
      product + out_of(evidence.finite, evidence.fits) + " fits have a finite NLL and estimates, " +
      out_of(evidence.converged, evidence.fits) + " end with an NLopt success status" +
      (!evidence.median_sigma_error ? std::string(".")
                                    : "; median |sigma - true sigma| " +
                                          format_fixed(*evidence.median_sigma_error, 3) + ".") +
      comparison;
  claim.explanation =
      evidence.fails
          ? std::string()
          : "The NLL is computed in log space with log-sum-exp (docs/model.md 6), so the policy's "
            "small probabilities (1/360 = 0.003 for a uniform policy) never underflow; the "
            "study's failure is a property of evaluating the likelihood as a product of "
            "probabilities, not of the method.";
  return claim;
}

}  // namespace

std::string to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::kReproduced:
      return "reproduced";
    case Verdict::kPartly:
      return "partly reproduced";
    case Verdict::kNotReproduced:
      return "not reproduced";
    case Verdict::kNotAssessable:
      return "not assessable";
  }
  return "not assessable";
}

std::vector<Claim> evaluate_claims(const ResultSet& results) {
  std::vector<Claim> claims = {claim_ai2_hardest(results),
                               claim_exponential_best(results),
                               claim_half_variance(results),
                               claim_primary_share(results),
                               claim_avoidance_secondary(results),
                               claim_imprecise(results),
                               claim_eps_zero(results),
                               claim_gaussian_opposite(results),
                               claim_likelihood_underflow(results)};
  // A "possible reasons" paragraph explains a difference from the study: none is needed where
  // the claim is reproduced.
  for (Claim& claim : claims) {
    if (claim.verdict == Verdict::kReproduced) claim.explanation.clear();
  }
  return claims;
}

}  // namespace abcirl::report

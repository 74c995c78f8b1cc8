#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <abcirl/analysis/bootstrap.h>
#include <abcirl/analysis/grid_extent.h>
#include <abcirl/analysis/pooled_distributions.h>
#include <abcirl/results/records.h>

namespace abcirl {

// The claims of the study (report sections 3-4) judged from the result tables: for each, the
// numbers the judgement rests on and its verdict. Each judge_* function states its threshold;
// the report generator words the findings. Pointers to experiments point into the ResultSet
// judged.

/// How the numbers compare with a claim of the study.
enum class Verdict { kReproduced, kPartly, kNotReproduced, kNotAssessable };

/// Medians closer than this count as equal: the same posterior predictive mode gives
/// bit-identical R-squared, anything else differs by far more.
inline constexpr double kClaimTie = 1e-9;

/// "Precise" for the claim on posterior entropy: at most 4 bits, as concentrated as a uniform
/// posterior on 16 of the 140 cells.
inline constexpr double kPreciseBits = 4.0;

/// A claim made of two parts: reproduced when both hold, partly when one does.
Verdict verdict_of_two(bool first, bool second);

/// A claim made of `total` comparisons: reproduced when all `agreeing` agree with the study,
/// partly when some do.
Verdict verdict_all_or_some(int agreeing, int total);

/// A claim of the study about "all cases": reproduced when every comparison agrees, partly
/// when most (more than half) do.
Verdict verdict_all_or_most(int agreeing, int total);

/// The methods the study itself ran: grid-scheme methods with its two kernels (exponential and
/// the Gaussian read literally). Every posterior method when none is present.
std::vector<std::string> study_methods(const ResultSet& results);

/// Pairs (exponential, literal Gaussian) of posterior methods that share a scheme, in method
/// order.
std::vector<std::pair<std::string, std::string>> kernel_pairs(const ResultSet& results);

// ---- Claim 1: AI 2 is the hardest to learn (section 3.1, Figs. 3-4) --------------------------

struct Ai2HardestEvidence {
  bool comparable = false;           ///< AI 2 and at least one other AI are in the results
  std::vector<std::string> methods;  ///< study_methods()
  int groups = 0;  ///< experiment x method groups with AI 2 and another AI (predictive-mode)
  int lowest = 0;  ///< groups in which AI 2 has the lowest median R-squared (primary steps)
  int map_groups = 0, map_lowest = 0;  ///< the same with the map predictor
  /// (AI, median R-squared over every experiment and study method), AIs with values.
  std::vector<std::pair<int, double>> median_by_ai;
  /// (AI k, AI 2 minus AI k): runs paired by experiment, obstacle set and method.
  std::vector<std::pair<int, PairedDifference>> versus;
  int negative = 0, runs = 0;  ///< AI 2's runs with a negative R-squared, of all its runs
  /// AI 2's true alpha when it lies above the grid's largest alpha.
  std::optional<double> off_grid_alpha;
  double grid_max_alpha = 0.0;
  bool hardest = false;          ///< every interval of `versus` below 0
  bool mostly_negative = false;  ///< more than half of AI 2's runs below 0
  Verdict verdict = Verdict::kNotAssessable;
};
Ai2HardestEvidence judge_ai2_hardest(const ResultSet& results);

// ---- Claim 2: the exponential kernel does best overall (section 3.1) -------------------------

/// Exponential minus literal Gaussian within one scheme, runs paired by experiment, AI and set.
struct KernelComparison {
  std::string exponential, gaussian;
  std::string scheme;  ///< the scheme both run, as its canonical text ("windowed:w=5")
  std::optional<PairedDifference> r2;                  ///< predictive-mode, primary steps
  std::optional<PairedDifference> log_score;           ///< out of sample, all steps
  std::optional<PairedDifference> held_out_log_score;  ///< all steps
};

struct ExponentialBestEvidence {
  /// Every scheme's comparison; the verdict rests on the study's scheme (`grid`) alone, the
  /// others (windowed) are an extension. Empty: not assessable.
  std::vector<KernelComparison> schemes;
  bool study_scheme_won = false;   ///< `grid`: both intervals above 0
  bool study_scheme_lost = false;  ///< `grid`: either interval below 0
  int won = 0;   ///< schemes where both the R-squared and the log score intervals lie above 0
  int lost = 0;  ///< schemes where either lies below 0
  std::vector<std::string> tied;  ///< the other schemes
  /// The study's example, AI 1's secondary controller in the alpha = 1 experiment, with the
  /// first scheme's kernels: runs with a positive R-squared of all.
  bool example_checked = false;
  bool example_reproduced =
      false;  ///< more than half positive with the exponential, fewer with the Gaussian
  std::string example_experiment;
  int example_gaussian_positive = 0, example_gaussian_runs = 0;
  int example_exponential_positive = 0, example_exponential_runs = 0;
  Verdict verdict = Verdict::kNotAssessable;
};
ExponentialBestEvidence judge_exponential_best(const ResultSet& results);

// ---- Claim 3: Experiments 1 and 3 mostly explain more than half the variance ------------------

/// An AI whose median R-squared is at most 0.5, with the bootstrap 95% interval of that median.
struct WeakAi {
  int ai = 0;
  double median = 0.0, low = 0.0, high = 0.0;
};

struct HalfVarianceExperiment {
  const ExperimentResults* experiment = nullptr;
  int above = 0, runs = 0;  ///< primary runs (of the study's methods) with R-squared above 0.5
  std::vector<WeakAi> weak;
  int map_above = 0, map_runs = 0;  ///< the same with the map predictor
};

struct HalfVarianceEvidence {
  std::vector<std::string> methods;  ///< study_methods()
  /// Experiments without a secondary or with a goal-seeking one (alpha < 0.5); empty: not
  /// assessable.
  std::vector<HalfVarianceExperiment> targets;
  /// The other experiments, for contrast (`weak` and the map counts unused).
  std::vector<HalfVarianceExperiment> others;
  std::vector<int> weak_ais;  ///< AIs weak in any target, in order of first appearance
  Verdict verdict = Verdict::kNotAssessable;
};
HalfVarianceEvidence judge_half_variance(const ResultSet& results);

// ---- Claim 4: the primary controller makes over 90% of the steps (Fig. 5) ---------------------

struct PrimaryShareExperiment {
  const ExperimentResults* experiment = nullptr;
  double median = 0.0;      ///< median share of the runs
  int above = 0, runs = 0;  ///< runs with a share above 0.9, of all
  double lowest = 0.0;
  int widest_ai = 0;  ///< the AI with the widest interquartile range of the shares
  double widest_iqr = 0.0;
};

struct PrimaryShareEvidence {
  std::vector<PrimaryShareExperiment> experiments;  ///< with a secondary; empty: not assessable
  bool typical_everywhere = false;  ///< median above 90% and most runs above it in every one
  int ai3_widest = 0;               ///< experiments where AI 3 has the widest spread
  bool dispersion = false;          ///< AI 3 widest in every experiment
  Verdict verdict = Verdict::kNotAssessable;
};
PrimaryShareEvidence judge_primary_share(const ResultSet& results);

// ---- Claim 5: the alpha = 1 secondary controller is the hardest (sections 3.1, 4) -------------

struct SecondaryMedians {
  std::string method;
  double alpha_one = 0.0;  ///< pooled median R-squared of the secondary's steps, alpha = 1
  double others = 0.0;     ///< the same over the other experiments with a secondary
};

struct AvoidanceSecondaryEvidence {
  /// Experiments with an alpha = 1 secondary, and with another one; either empty: not
  /// assessable.
  std::vector<const ExperimentResults*> alpha_one, others;
  std::vector<SecondaryMedians> medians;  ///< study methods with values in both
  int lower = 0;                          ///< methods whose alpha = 1 median is the lower
  /// The alpha = 1 experiments minus the others, paired by AI, obstacle set and method.
  std::optional<PairedDifference> paired;
  int alpha_one_negative = 0, alpha_one_runs = 0;  ///< secondary runs with R-squared < 0
  int others_negative = 0, others_runs = 0;
  /// AI x method groups whose Pearson correlation of R-squared (all steps) with the primary
  /// share is positive, of those where it is defined.
  int alpha_one_positive = 0, alpha_one_defined = 0;
  int others_positive = 0, others_defined = 0;
  bool secondary_off_grid = false;  ///< alpha = 1 lies above the grid's largest alpha
  double grid_max_alpha = 0.0;
  Verdict verdict = Verdict::kNotAssessable;
};
AvoidanceSecondaryEvidence judge_avoidance_secondary(const ResultSet& results);

// ---- Claim 6: posteriors are rarely precise (section 3.3, Figs. 8-9) -------------------------

struct MethodEntropy {
  std::string method;
  double median_entropy = 0.0;  ///< median of the runs' median entropies, bits
  double near_max_share = 0.0;  ///< share of steps within 0.01 bit of the maximum
  double precise_share = 0.0;   ///< share of steps below kPreciseBits
};

struct ImpreciseEvidence {
  std::vector<std::string> study;      ///< study_methods()
  std::vector<MethodEntropy> methods;  ///< every posterior method with entropy rows
  int study_imprecise = 0;             ///< study methods precise in under 10% of the steps
  int study_count = 0;                 ///< study methods with entropy rows; 0: not assessable
  Verdict verdict = Verdict::kNotAssessable;
};
ImpreciseEvidence judge_imprecise(const ResultSet& results);

// ---- Claim 7: epsilon = 0 gets far more probability than any other angle (section 3.2) -------

struct EpsilonZeroEvidence {
  int groups = 0;     ///< experiment x AI x method groups with epsilon rows; 0: not assessable
  int mode_zero = 0;  ///< groups whose most probable angle is 0
  /// P(0) over the next most probable angle: median and lowest over the groups.
  std::optional<double> median_ratio, lowest_ratio;
  int far_more = 0;  ///< groups whose P(0) is at least kFarMore times the next angle's
  Verdict verdict = Verdict::kNotAssessable;
};
/// "Far more" for claim 7: P(epsilon = 0) at least twice the next most probable angle's.
inline constexpr double kFarMore = 2.0;
EpsilonZeroEvidence judge_epsilon_zero(const ResultSet& results);

// ---- Claim 8: the Gaussian kernel puts more probability on large epsilon (section 3.2) -------

struct OppositeMoves {
  std::string exponential, gaussian;
  /// The Gaussian's P(epsilon > 90) minus the exponential's, paired by run (all steps).
  std::optional<PairedDifference> paired;
  bool pooled = false;  ///< both kernels have steps; the summaries below are set
  EpsilonSummary gaussian_pooled, exponential_pooled;  ///< everything pooled
};

struct GaussianOppositeEvidence {
  std::vector<OppositeMoves> schemes;  ///< kernel_pairs(); empty: not assessable
  int groups = 0;          ///< experiment x AI x scheme groups where both kernels have steps
  int higher = 0;          ///< groups where the Gaussian's pooled P(epsilon > 90) is the higher
  int schemes_higher = 0;  ///< schemes whose paired interval lies above 0
  Verdict verdict = Verdict::kNotAssessable;
};
GaussianOppositeEvidence judge_gaussian_opposite(const ResultSet& results);

// ---- Claim 9: likelihood IRL fails by arithmetic underflow (section 2.3) ---------------------

struct LikelihoodUnderflowEvidence {
  int fits = 0;       ///< pooled MLE fits (`mle`) on the primary steps; 0: not assessable
  int finite = 0;     ///< with a finite NLL and estimates
  int converged = 0;  ///< ending with an NLopt success status and an estimate
  std::optional<double> median_sigma_error;  ///< median |sigma - true sigma|
  /// The first study method, and `mle` minus it on the held-out log score (primary steps).
  std::string compared_method;
  std::optional<PairedDifference> held_out;
  bool fails = false;  ///< at most half of the fits finite: the study's failure
  /// Steps after which the naive product of the per-step probabilities underflows a double
  /// (below 4.9e-324, e^-744.4): 744.4 over the median NLL per step of the fits.
  std::optional<int> underflow_steps;
  int longest_steps = 0;  ///< the most steps of a fit with a finite NLL
  Verdict verdict = Verdict::kNotAssessable;
};
LikelihoodUnderflowEvidence judge_likelihood_underflow(const ResultSet& results);

}  // namespace abcirl

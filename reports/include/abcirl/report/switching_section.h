#pragma once

#include <optional>
#include <string>
#include <vector>

#include <abcirl/report/gnuplot.h>
#include <abcirl/results/load_results.h>

namespace abcirl::report {

/// Fig. 10: the first AI's first run of the first experiment with a secondary controller whose
/// run folder has switching.csv (docs/formats.md): that run's path coloured by the switching fit's
/// P(secondary), with the recorded takeovers marked. std::nullopt when no experiment has such a
/// run. Reads the run's trajectory.transitions.csv and switching.csv.
std::optional<Figure> switching_figure(const ResultSet& results);

/// Section "Who is in control" (docs/switching.md): per experiment x AI, from each experiment's
/// attribution.csv, the scores of the unlabelled switching fit against the recorded labels,
/// the false-switch rate and model selection, and theta recovery beside the labelled MLE;
/// the per-controller R-squared and entropy of the first method on recorded and on inferred
/// labels (runs with per-step tables); for every results folder of kind "switching" (a
/// stochastic takeover rule, experiment4.json) the fit, each candidate rule, the ablations and
/// the baselines with AUROC, F1, Brier score and takeovers found, and the learned rules' dwell
/// and hazard; then Fig. 10. Empty when no experiment folder has
/// attribution.csv. Throws InputError for a malformed table. The tables are read here, so they are
/// not part of ResultSet::input_fingerprint.
std::string switching_section(const ResultSet& results, const std::vector<Figure>& figures,
                              std::string& appendix);

}  // namespace abcirl::report

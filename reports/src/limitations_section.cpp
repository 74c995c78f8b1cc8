// The report's limitations: what its design leaves out, stated once, so that no section has to
// repeat it. Each item names the section or document that holds the evidence.

#include <string>

#include <abcirl/report/sections.h>

namespace abcirl::report {

std::string limitations_section() {
  return "## Limitations\n\n"
         "- **Simulated demonstrators only.** Every trajectory is made by the project's own "
         "simulator (docs/model.md 1): the APF controller of the study, and in the calibration "
         "experiment the LMDP policy and the RL controller. Nothing here is measured on human "
         "data, where the takeover rule, the noise and the obstacles' motion are all unknown.\n"
         "- **One model family.** Every method fits the one-step RL controller or its LMDP "
         "policy (docs/model.md 3 and 6), while the study's data come from the APF controller. "
         "The rows of the `rl` demonstrator in section 8 show how much of each method's error "
         "is that misfit; the `TC` baseline of the comparison shows how far from the data's "
         "own controller every fitted model stays.\n"
         "- **The takeover rule is given in the study's experiments.** The switching fit of "
         "Experiments 1 to 3 knows the generator's dwell and trigger distance; the learned rule "
         "is judged on Experiment 4 only, and it finds takeovers where none exist when it is "
         "allowed on Experiment 1 (docs/switching.md). The closed-loop check runs the fixed "
         "rule.\n"
         "- **Few independent units.** The runs of one obstacle set share their obstacles "
         "across AIs and experiments, so the intervals resample obstacle sets, and the held-out "
         "comparison fits on half of them and tests on the other half: its intervals rest on "
         "those few sets, not on the number of runs.\n"
         "- **Short calibration runs.** The calibration experiment's runs are shorter than the "
         "study's (its configuration is in APPENDIX.md), so its coverage says how the methods "
         "behave on that much data; `calibration-2000.json` holds the study's length and is "
         "not run by the main command (docs/performance.md gives its cost).\n"
         "- **A grid prior.** The grid methods and the likelihood posterior see only the "
         "study's cells; a truth between cells or beyond them (AI 2's alpha) is recovered at "
         "best to its nearest cell (section 8, grid sensitivity).\n\n";
}

}  // namespace abcirl::report

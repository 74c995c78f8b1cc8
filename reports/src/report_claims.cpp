// The section of the claims of the study: their findings and verdicts (analysis/ judges them,
// claims.cpp words them).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/format.h>
#include <abcirl/core/version.h>
#include <abcirl/numerics/statistics.h>
#include <abcirl/report/figures.h>
#include <abcirl/report/markdown.h>
#include <abcirl/report/report.h>
#include <abcirl/report/section_helpers.h>
#include <abcirl/report/sections.h>

namespace abcirl::report {
using namespace section_helpers;

// ---- Claims ----------------------------------------------------------------------------------

std::string claims_section(const std::vector<Claim>& claims, std::string& appendix) {
  std::string text = "## Claims of the study, checked\n\n";
  std::string details;
  text +=
      "Each verdict is computed from the tables in `analysis/` (`abcirl/analysis/claims.h`) and "
      "listed in the summary above; each finding states its threshold, and comparisons between "
      "methods cite "
      "the bootstrap 95% interval of the median paired difference. A \"possible reasons\" "
      "paragraph appears only where the verdict differs from the study.\n\n";
  std::vector<std::string> differing;
  for (std::size_t k = 0; k < claims.size(); ++k) {
    const Claim& claim = claims[k];
    details += "### Claim " + std::to_string(k + 1) + ": " + claim.title + "\n\n";
    details += "- **Study:** " + claim.study + "\n";
    details += "- **This run:** " + claim.finding + "\n";
    details += "- **Verdict:** " + to_string(claim.verdict) +
               (claim.qualifier.empty() ? "" : " (" + claim.qualifier + ")") + ".\n";
    if (!claim.explanation.empty()) {
      details += "- **Possible reasons:** " + claim.explanation + "\n";
      differing.push_back(std::to_string(k + 1));
    }
    details += "\n";
  }
  if (!differing.empty()) {
    text += "The verdict differs from the study for claim" +
            std::string(differing.size() == 1 ? " " : "s ") + join(differing) + ".\n\n";
  }
  text +=
      to_appendix(appendix, "Claims of the study, one by one", details,
                  "Each claim with the study's words, this run's finding, its threshold and the "
                  "possible reasons for a difference");
  return text;
}

}  // namespace abcirl::report

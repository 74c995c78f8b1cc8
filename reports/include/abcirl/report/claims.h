#pragma once

#include <string>
#include <vector>

#include <abcirl/analysis/claims.h>
#include <abcirl/results/records.h>

namespace abcirl::report {

/// "reproduced", "partly reproduced", "not reproduced" or "not assessable".
std::string to_string(Verdict verdict);

/// One claim of the study in words, with the verdict abcirl/analysis/claims.h judges it by.
/// Every number in `finding` comes from the tables; nothing here is fixed text about results.
struct Claim {
  std::string title;    ///< short name, e.g. "AI 2 is hardest to learn"
  std::string study;    ///< what the study says, with its figure or section
  std::string finding;  ///< this run's numbers (Markdown)
  Verdict verdict = Verdict::kNotAssessable;
  std::string qualifier;    ///< a few words that narrow the verdict, may be empty
  std::string explanation;  ///< docs/model.md choices that could explain a difference (Markdown)
};

/// Each claim of the study (report sections 3-4) judged on `results` and worded.
std::vector<Claim> evaluate_claims(const ResultSet& results);

}  // namespace abcirl::report

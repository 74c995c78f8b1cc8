#pragma once

#include <string>
#include <vector>

#include <abcirl/report/results.h>

namespace abcirl::report {

/// How this run's numbers compare with a claim of the study.
enum class Verdict { kReproduced, kPartly, kNotReproduced, kNotAssessable };

/// "reproduced", "partly reproduced", "not reproduced" or "not assessable".
std::string to_string(Verdict verdict);

/// One claim of the study, checked against the tables. Every number in `finding` is
/// computed from them; nothing here is fixed text about results.
struct Claim {
  std::string title;    ///< short name, e.g. "AI 2 is hardest to learn"
  std::string study;    ///< what the study says, with its figure or section
  std::string finding;  ///< this run's numbers (Markdown)
  Verdict verdict = Verdict::kNotAssessable;
  std::string qualifier;    ///< a few words that narrow the verdict, may be empty
  std::string explanation;  ///< docs/model.md choices that could explain a difference (Markdown)
};

/// The methods the study itself ran: grid-scheme methods with its two kernels (exponential and
/// the Gaussian read literally). Every posterior method when none is present.
std::vector<std::string> study_methods(const ResultSet& results);

/// Checks each claim of the study (report sections 3-4) against `results`.
std::vector<Claim> evaluate_claims(const ResultSet& results);

}  // namespace abcirl::report

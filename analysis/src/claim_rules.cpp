// What the claims share: the verdict rules, the study's methods and the kernel pairs.
#include <abcirl/analysis/claims.h>
#include <abcirl/analysis/method_labels.h>
#include <abcirl/analysis/result_groups.h>

namespace abcirl {
namespace {

bool is_exponential(const std::string& method) {
  return kernel_of(method).rfind("exponential", 0) == 0;
}

bool is_literal_gaussian(const std::string& method) { return kernel_of(method) == "gaussian"; }

}  // namespace

Verdict verdict_of_two(bool first, bool second) {
  if (first && second) return Verdict::kReproduced;
  if (first || second) return Verdict::kPartly;
  return Verdict::kNotReproduced;
}

Verdict verdict_all_or_some(int agreeing, int total) {
  return agreeing == total ? Verdict::kReproduced
         : agreeing > 0    ? Verdict::kPartly
                           : Verdict::kNotReproduced;
}

Verdict verdict_all_or_most(int agreeing, int total) {
  return agreeing == total      ? Verdict::kReproduced
         : 2 * agreeing > total ? Verdict::kPartly
                                : Verdict::kNotReproduced;
}

std::vector<std::string> study_methods(const ResultSet& results) {
  std::vector<std::string> methods;
  const std::vector<std::string> all = posterior_methods(results);
  for (const std::string& method : all) {
    if (scheme_of(method) == "grid" && (is_exponential(method) || is_literal_gaussian(method))) {
      methods.push_back(method);
    }
  }
  return methods.empty() ? all : methods;
}

std::vector<std::pair<std::string, std::string>> kernel_pairs(const ResultSet& results) {
  std::vector<std::pair<std::string, std::string>> pairs;
  const std::vector<std::string> methods = posterior_methods(results);
  for (const std::string& exponential : methods) {
    if (!is_exponential(exponential)) continue;
    for (const std::string& gaussian : methods) {
      if (is_literal_gaussian(gaussian) && scheme_of(gaussian) == scheme_of(exponential)) {
        pairs.emplace_back(exponential, gaussian);
      }
    }
  }
  return pairs;
}

}  // namespace abcirl

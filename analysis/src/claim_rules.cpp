// What the claims share: the verdict rules, the study's methods and the kernel pairs.
#include <abcirl/analysis/claims.h>
#include <abcirl/analysis/result_groups.h>

namespace abcirl {
namespace {

// The study's kernels and scheme by their registered names, read from the methods' typed
// descriptions (never from the label text): a kernel named "exponential-x" is not the study's.
bool is_exponential(const MethodDescription* method) {
  return method && method->kernel == "exponential";
}

// The Gaussian kernel as the study defines it (report eq. 5): every parameter at its default.
bool is_literal_gaussian(const MethodDescription* method) {
  return method && method->kernel == "gaussian" && method->kernel_at_defaults();
}

bool on_study_scheme(const MethodDescription* method) { return method && method->scheme == "grid"; }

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
    const MethodDescription* description = results.describe(method);
    if (on_study_scheme(description) &&
        (is_exponential(description) || is_literal_gaussian(description))) {
      methods.push_back(method);
    }
  }
  return methods.empty() ? all : methods;
}

std::vector<std::pair<std::string, std::string>> kernel_pairs(const ResultSet& results) {
  std::vector<std::pair<std::string, std::string>> pairs;
  const std::vector<std::string> methods = posterior_methods(results);
  for (const std::string& exponential : methods) {
    const MethodDescription* first = results.describe(exponential);
    if (!is_exponential(first)) continue;
    for (const std::string& gaussian : methods) {
      const MethodDescription* second = results.describe(gaussian);
      if (is_literal_gaussian(second) && second->same_scheme(*first)) {
        pairs.emplace_back(exponential, gaussian);
      }
    }
  }
  return pairs;
}

}  // namespace abcirl

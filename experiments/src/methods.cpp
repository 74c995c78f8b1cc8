#include <abcirl/experiments/methods.h>
#include <abcirl/likelihood_scheme/likelihood_scheme.h>

namespace abcirl {

// One line per library that registers methods (docs/extending.md).
void register_all_methods() { register_likelihood_methods(); }

std::optional<std::pair<std::size_t, std::size_t>> first_duplicate(
    const std::vector<std::string>& labels) {
  for (std::size_t k = 1; k < labels.size(); ++k) {
    for (std::size_t j = 0; j < k; ++j) {
      if (labels[j] == labels[k]) return std::pair{j, k};
    }
  }
  return std::nullopt;
}

}  // namespace abcirl

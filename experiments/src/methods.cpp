#include <abcirl/experiments/methods.h>
#include <abcirl/likelihood/likelihood_scheme.h>

namespace abcirl {

// One line per library that registers methods (docs/extending.md).
void register_all_methods() { register_likelihood_methods(); }

}  // namespace abcirl

#include <abcirl/abc/scheme.h>
#include <abcirl/experiments/methods.h>

namespace abcirl {

void register_all_methods() { register_builtin_methods(); }

}  // namespace abcirl

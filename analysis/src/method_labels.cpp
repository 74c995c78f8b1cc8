#include <abcirl/analysis/method_labels.h>

namespace abcirl {

std::string kernel_of(const std::string& method) {
  const std::size_t slash = method.find('/');
  return slash == std::string::npos ? std::string() : method.substr(slash + 1);
}

std::string scheme_of(const std::string& method) { return method.substr(0, method.find('/')); }

}  // namespace abcirl

#include <abcirl/core/error.h>

namespace abcirl {

std::string describe_bad_value(const std::string& where, const std::string& name,
                               const std::string& value, const std::string& expected) {
  std::string message = where.empty() ? std::string() : where + ": ";
  message += "'" + name + "' = " + value + ": expected " + expected;
  return message;
}

}  // namespace abcirl

#include <algorithm>
#include <cctype>
#include <cstdio>

#include <abcirl/results/naming.h>

namespace abcirl {

std::string method_slug(const std::string& method) {
  std::string slug = method;
  for (char& c : slug) {
    if (c == '/' || c == ':') c = '_';
    if (c == '=') c = '-';
  }
  return slug;
}

std::string run_folder_name(int ai, long long set) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "ai%d-set%02lld", ai, set);
  return buffer;
}

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t end_a = i;
      std::size_t end_b = j;
      while (end_a < a.size() && std::isdigit(static_cast<unsigned char>(a[end_a]))) ++end_a;
      while (end_b < b.size() && std::isdigit(static_cast<unsigned char>(b[end_b]))) ++end_b;
      std::string digits_a = a.substr(i, end_a - i);
      std::string digits_b = b.substr(j, end_b - j);
      digits_a.erase(0, std::min(digits_a.find_first_not_of('0'), digits_a.size()));
      digits_b.erase(0, std::min(digits_b.find_first_not_of('0'), digits_b.size()));
      if (digits_a.size() != digits_b.size()) return digits_a.size() < digits_b.size();
      if (digits_a != digits_b) return digits_a < digits_b;
      i = end_a;
      j = end_b;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if ((a.size() - i) != (b.size() - j)) return (a.size() - i) < (b.size() - j);
  return a < b;
}

}  // namespace abcirl

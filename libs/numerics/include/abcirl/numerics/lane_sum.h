#pragma once

#include <array>
#include <cstddef>

namespace abcirl {

/// The sum of N lane partial sums, added in index order. Hot loops accumulate into N lanes
/// under `omp simd` and reduce with this, so their sums do not depend on the vector width
/// the compiler picks (the NLL of libs/likelihood, the weighted NLL of libs/switching).
template <std::size_t N>
inline double lane_sum(const std::array<double, N>& partial) {
  double total = 0.0;
  for (const double value : partial) total += value;
  return total;
}

}  // namespace abcirl

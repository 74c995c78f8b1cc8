#pragma once

#include <cmath>
#include <numbers>
#include <random>

// Portable random variates: the same numbers from the same seed with every standard library,
// which std::uniform_real_distribution and std::normal_distribution do not promise (their
// algorithms are implementation-defined). Everything that lands in a result draws through these.
namespace abcirl {

/// u = (draw >> 11) * 2^-53, uniform on [0, 1) (docs/model.md 1; the obstacle sets use the same).
inline double portable_uniform(std::mt19937_64& generator) {
  return static_cast<double>(generator() >> 11) * 0x1p-53;
}

/// A standard normal variate by Box-Muller from two portable uniforms (the cosine branch only,
/// so one variate costs two draws and the sequence does not depend on a cached second value).
inline double portable_normal(std::mt19937_64& generator) {
  const double u1 = 1.0 - portable_uniform(generator);  // (0, 1]: the logarithm stays finite
  const double u2 = portable_uniform(generator);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace abcirl

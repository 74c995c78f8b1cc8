#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace abcirl::likelihood_detail {

/// a * b + c, fused when the target has FMA.
inline double multiply_add(double a, double b, double c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

/// Lowest argument of fast_exp: exp(-708) = 3.3e-308 is still a normal double.
inline constexpr double kFastExpFloor = -708.0;

/// exp(x) for x in [kFastExpFloor, 0], branch-free so that loops calling it vectorise; within
/// 2 ulp of std::exp there (1 ulp with FMA), exp(0) = 1 exactly. The same algorithm and
/// coefficients as fast_exp in libs/controllers/src/boundary_fields.cpp (range reduction by
/// the shifter trick with fdlibm's split ln 2, degree-11 Chebyshev fit of e^r on
/// [-ln 2 / 2, ln 2 / 2], 2^n added to the exponent bits); the NLL's log-sum-exp spends most
/// of its time here. One shared header for both would be better (see the library's report).
inline double fast_exp(double x) {
  constexpr double kShifter = 0x1.8p52;
  constexpr double kLog2E = 0x1.71547652b82fep0;
  constexpr double kLn2High = 0x1.62e42feep-1;
  constexpr double kLn2Low = 0x1.a39ef35793c76p-33;
  const double shifted = multiply_add(x, kLog2E, kShifter);
  const double n = shifted - kShifter;
  double r = multiply_add(n, -kLn2High, x);
  r = multiply_add(n, -kLn2Low, r);
  double p = 0x1.af631d0059becp-26;
  p = multiply_add(p, r, 0x1.28b4057f44145p-22);
  p = multiply_add(p, r, 0x1.71ddf5749d126p-19);
  p = multiply_add(p, r, 0x1.a01991ac8730ap-16);
  p = multiply_add(p, r, 0x1.a01a01b14378fp-13);
  p = multiply_add(p, r, 0x1.6c16c187fbe02p-10);
  p = multiply_add(p, r, 0x1.111111110f225p-7);
  p = multiply_add(p, r, 0x1.555555554f0cfp-5);
  p = multiply_add(p, r, 0x1.555555555555ap-3);
  p = multiply_add(p, r, 0x1.0000000000011p-1);
  p = multiply_add(p, r, 1.0);
  p = multiply_add(p, r, 1.0);
  const std::uint64_t exponent = std::bit_cast<std::uint64_t>(shifted) << 52;
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(p) + exponent);
}

}  // namespace abcirl::likelihood_detail

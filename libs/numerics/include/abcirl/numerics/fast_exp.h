#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

// Branch-free exponentials for the hot loops of the field evaluation (controllers) and the
// log-sum-exps of the likelihood and the switching fit: loops that call them vectorise, which
// std::exp does not allow (docs/performance.md). Results within 2 ulp of libm on the stated
// domains (tests/numerics/fast_exp_test.cpp).
namespace abcirl::fast_math {

/// a * b + c, fused (one rounding) when the target has FMA, else two roundings. Only
/// fast_exp2 uses it, so the build flags change fast_exp2's last bit and nothing else here.
inline double multiply_add(double a, double b, double c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

/// Lowest argument of fast_exp2: 2^-1020 is still a normal double, so the exponent
/// arithmetic below cannot underflow.
inline constexpr double kFastExp2Floor = -1020.0;

/// 2^y for y in [kFastExp2Floor, 0], branch-free so that the loops calling it vectorise
/// (4 lanes with AVX2; docs/performance.md). The fields need e^x = 2^(x log2 e); folding
/// log2 e into the caller's scale saves the Cody-Waite reduction (three FMAs a term).
///
/// y = n + f with n = round(y), |f| <= 1/2: adding 1.5 * 2^52 rounds y to an integer held in
/// the low mantissa bits (the usual shifter trick), and f = y - n is exact. 2^f is the
/// degree-11 Chebyshev fit on [-1/2, 1/2] (mpmath chebyfit; relative error 2e-17 with its
/// coefficients rounded to double), and 2^n enters by adding n to the exponent bits.
/// Relative error within 1 ulp of the exact 2^y; 2^0 = 1 exactly.
inline double fast_exp2(double y) {
  constexpr double kShifter = 0x1.8p52;
  const double shifted = y + kShifter;
  const double n = shifted - kShifter;
  const double f = y - n;
  double p = 0x1.e9ec1fcb69a7fp-32;
  p = multiply_add(p, f, 0x1.e6228acd1c6e5p-28);
  p = multiply_add(p, f, 0x1.b524ebd13a55fp-24);
  p = multiply_add(p, f, 0x1.62bfc2c86d700p-20);
  p = multiply_add(p, f, 0x1.ffcbfc6da6ed1p-17);
  p = multiply_add(p, f, 0x1.430913112c61bp-13);
  p = multiply_add(p, f, 0x1.5d87fe78a3f9cp-10);
  p = multiply_add(p, f, 0x1.3b2ab6fb9f1a5p-7);
  p = multiply_add(p, f, 0x1.c6b08d704a0c6p-5);
  p = multiply_add(p, f, 0x1.ebfbdff82c5aep-3);
  p = multiply_add(p, f, 0x1.62e42fefa39efp-1);
  p = multiply_add(p, f, 1.0);
  // The low 52 bits of `shifted` are n (two's complement); shifted into the exponent field
  // they add n to p's binary exponent. Unsigned, so a negative n wraps as intended.
  const std::uint64_t exponent = std::bit_cast<std::uint64_t>(shifted) << 52;
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(p) + exponent);
}

/// Lowest argument of fast_exp: exp(-708) = 3.3e-308 is still a normal double.
inline constexpr double kFastExpFloor = -708.0;

/// exp(x) for x in [kFastExpFloor, 0], branch-free so that loops calling it vectorise; within
/// 2 ulp of std::exp there (1 ulp with FMA), exp(0) = 1 exactly. Range reduction by the
/// shifter trick with fdlibm's split ln 2, a degree-11 Chebyshev fit of e^r on
/// [-ln 2 / 2, ln 2 / 2], and 2^n added to the exponent bits. The likelihood's log-sum-exp
/// spends most of its time here.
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

/// Single-precision a * b + c, fused when the target has FMA (as multiply_add above).
inline float multiply_add(float a, float b, float c) {
#ifdef __FMA__
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

/// Lowest argument of fast_expf: exp(-87) = 1.6e-38 is still a normal float.
inline constexpr float kFastExpfFloor = -87.0f;

/// exp(x) in single precision for x in [kFastExpfFloor, 0], branch-free so that loops calling
/// it vectorise in 8 lanes with AVX2 (twice fast_exp's): the profile scan of the likelihood,
/// which only ranks basins (docs/model.md 6). Range reduction by the shifter 1.5 * 2^23 with
/// the split ln 2 of Cephes (its high part has 9 significant bits, so n ln2_high is exact for
/// |n| <= 128), then Cephes expf's degree-7 polynomial e^r = 1 + r + r^2 p(r) on
/// [-ln 2 / 2, ln 2 / 2], and 2^n added to the exponent bits. Within 2 ulp of the correctly
/// rounded exp (tests/numerics/fast_exp_test.cpp); exp(0) = 1 exactly.
inline float fast_expf(float x) {
  constexpr float kShifter = 0x1.8p23f;
  constexpr float kLog2E = 0x1.715476p0f;
  constexpr float kLn2High = 0x1.62e400p-1f;
  constexpr float kLn2Low = 0x1.7f7d1cp-20f;
  const float shifted = multiply_add(x, kLog2E, kShifter);
  const float n = shifted - kShifter;
  float r = multiply_add(n, -kLn2High, x);
  r = multiply_add(n, -kLn2Low, r);
  float p = 1.9875691500e-4f;
  p = multiply_add(p, r, 1.3981999507e-3f);
  p = multiply_add(p, r, 8.3334519073e-3f);
  p = multiply_add(p, r, 4.1665795894e-2f);
  p = multiply_add(p, r, 1.6666665459e-1f);
  p = multiply_add(p, r, 5.0000001201e-1f);
  p = multiply_add(p, r * r, r);
  p += 1.0f;
  // The low 23 bits of `shifted` hold n (two's complement), as in fast_exp.
  const std::uint32_t exponent = std::bit_cast<std::uint32_t>(shifted) << 23;
  return std::bit_cast<float>(std::bit_cast<std::uint32_t>(p) + exponent);
}

}  // namespace abcirl::fast_math

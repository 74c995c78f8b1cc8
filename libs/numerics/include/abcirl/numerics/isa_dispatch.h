#pragma once

/// A hot kernel compiled twice: for the build's own instruction set (x86-64-v3 by default,
/// docs/performance.md "Compiler flags") and, when that is AVX2 without AVX-512 and the
/// compiler is GCC, once more for x86-64-v4, chosen at run time by the CPU. Both variants run
/// the same scalar operations in each lane (no -ffast-math, -ffp-contract=off, FMA only where
/// the code asks for it, lane partials added in a fixed order), so they give the same bits;
/// the wider registers only do more lanes at once. Eigen inside a body keeps the packets of the
/// translation unit's flags (its choice is made by the preprocessor, not per function).
///
/// Usage: the body as an ABCIRL_KERNEL_BODY function, a baseline wrapper, and under
/// ABCIRL_HAS_AVX512_VARIANT an ABCIRL_TARGET_AVX512 wrapper; dispatch with
/// cpu_runs_avx512_variant().
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__AVX2__) && \
    defined(__FMA__) && !defined(__AVX512F__)
#define ABCIRL_HAS_AVX512_VARIANT 1
#define ABCIRL_TARGET_AVX512 __attribute__((target("arch=x86-64-v4")))
#else
#define ABCIRL_HAS_AVX512_VARIANT 0
#define ABCIRL_TARGET_AVX512
#endif

/// Inlined into each variant, so that it is compiled for that variant's instruction set.
#define ABCIRL_KERNEL_BODY [[gnu::always_inline]] inline

namespace abcirl {

/// True when the AVX-512 variants exist in this build and the CPU runs x86-64-v4, unless the
/// environment variable ABCIRL_ISA is "baseline" (read once, at the first call) or
/// use_baseline_variants(true) was called: both keep the build's own variants, for comparison.
bool cpu_runs_avx512_variant();

/// Makes cpu_runs_avx512_variant() false (true) or lets it follow the CPU again (false), from
/// any thread, so that a test can run both variants of a kernel in one process.
void use_baseline_variants(bool baseline);

/// Whether the CPU runs the AVX-512 variants of this build, whatever use_baseline_variants()
/// and ABCIRL_ISA say (false in a build without them).
bool avx512_variants_available();

}  // namespace abcirl

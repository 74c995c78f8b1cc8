#include <atomic>
#include <cstdlib>
#include <cstring>

#include <abcirl/numerics/isa_dispatch.h>

namespace abcirl {
namespace {

bool requested_baseline() {
  const char* isa = std::getenv("ABCIRL_ISA");
  return isa != nullptr && std::strcmp(isa, "baseline") == 0;
}

std::atomic<bool>& forced_baseline() {
  static std::atomic<bool> forced{requested_baseline()};
  return forced;
}

}  // namespace

bool avx512_variants_available() {
#if ABCIRL_HAS_AVX512_VARIANT
  static const bool available = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("x86-64-v4") != 0;
  }();
  return available;
#else
  return false;
#endif
}

bool cpu_runs_avx512_variant() {
  return avx512_variants_available() && !forced_baseline().load(std::memory_order_relaxed);
}

void use_baseline_variants(bool baseline) {
  forced_baseline().store(baseline, std::memory_order_relaxed);
}

}  // namespace abcirl

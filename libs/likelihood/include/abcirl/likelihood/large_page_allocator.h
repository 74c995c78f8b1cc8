#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <sys/mman.h>

namespace abcirl {

/// A std::allocator for the likelihood's large per-run buffers (the FieldBank's 2.9 MB a sigma
/// for a 2000-step run): blocks of at least kLargePage bytes are aligned to it and offered to
/// the kernel as transparent huge pages (madvise), so a fresh buffer costs one page fault per
/// 2 MiB instead of one per 4 KiB; smaller blocks come from operator new. The contents are the
/// same either way; a kernel without huge pages simply ignores the advice.
template <typename T>
struct LargePageAllocator {
  using value_type = T;
  static constexpr std::size_t kLargePage = std::size_t{2} << 20;

  LargePageAllocator() = default;
  template <typename U>
  LargePageAllocator(const LargePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t count) {
    const std::size_t bytes = count * sizeof(T);
    if (bytes < kLargePage) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kLargePage - 1) / kLargePage * kLargePage;
    void* block = std::aligned_alloc(kLargePage, rounded);
    if (block == nullptr) throw std::bad_alloc();
    madvise(block, rounded, MADV_HUGEPAGE);  // advice only: its failure changes nothing
    return static_cast<T*>(block);
  }
  void deallocate(T* block, std::size_t count) noexcept {
    if (count * sizeof(T) < kLargePage) {
      ::operator delete(block);
    } else {
      std::free(block);
    }
  }
  template <typename U>
  bool operator==(const LargePageAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace abcirl

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "lmdp_samples.h"
#include <abcirl/likelihood/large_page_allocator.h>
#include <abcirl/likelihood/scan_data.h>

namespace abcirl {
namespace {

// The reserved storage never moves, and it holds the same bits as a bank grown step by step.
TEST(FieldBank, ReservedStorageHoldsTheSameOffsetsAsAGrownBank) {
  const Trajectory run = testing::first_steps(40);
  const std::vector<double> sigmas = {0.35, 0.55, 1.15};
  FieldBank grown(sigmas);
  FieldBank reserved(sigmas, run.size());
  grown.add_evaluated(run, FieldEvaluation::kFast);
  reserved.add_evaluated(run, FieldEvaluation::kFast);
  const float* first = reserved.repulsive(0, 0);
  for (int k = 1; k < run.size(); ++k) {
    grown.add_evaluated(run, FieldEvaluation::kFast);
    reserved.add_evaluated(run, FieldEvaluation::kFast);
  }
  ASSERT_EQ(reserved.size(), run.size());
  EXPECT_EQ(reserved.repulsive(0, 0), first);  // never moved
  const std::size_t bytes = sizeof(float) * kHeadingCount;
  for (int k = 0; k < run.size(); ++k) {
    EXPECT_EQ(std::memcmp(grown.attractive(k), reserved.attractive(k), bytes), 0) << k;
    for (int s = 0; s < static_cast<int>(sigmas.size()); ++s) {
      EXPECT_EQ(std::memcmp(grown.repulsive(s, k), reserved.repulsive(s, k), bytes), 0) << k;
    }
  }
}

TEST(FieldBank, RejectsANegativeCapacity) {
  EXPECT_THROW(FieldBank({0.55}, -1), std::invalid_argument);
}

// A block of a few huge pages is aligned to one and holds what is written to it; a small block
// comes from operator new.
TEST(LargePageAllocator, AlignsLargeBlocksAndKeepsTheirContents) {
  using Allocator = LargePageAllocator<float>;
  std::vector<float, Allocator> large(3 * Allocator::kLargePage / sizeof(float) + 5);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % Allocator::kLargePage, 0u);
  for (std::size_t k = 0; k < large.size(); ++k) large[k] = static_cast<float>(k % 1000);
  double sum = 0.0;
  for (const float value : large) sum += value;
  const auto n = static_cast<double>(large.size());
  EXPECT_NEAR(sum, 499.5 * n, 1000.0 * 1000.0);
  EXPECT_EQ(large.back(), static_cast<float>((large.size() - 1) % 1000));
  std::vector<float, Allocator> small(100, 2.0f);
  EXPECT_EQ(small[99], 2.0f);
}

}  // namespace
}  // namespace abcirl

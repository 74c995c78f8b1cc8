#include <cstring>
#include <stdexcept>

#include <gtest/gtest.h>

#include "lmdp_samples.h"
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

}  // namespace
}  // namespace abcirl

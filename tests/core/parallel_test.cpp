#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <abcirl/core/parallel.h>

namespace abcirl {
namespace {

TEST(ForEachInParallel, CallsEveryIndexOnceWhateverTheThreadCount) {
  for (const int threads : {1, 2, 7}) {
    std::vector<int> calls(50, 0);
    for_each_in_parallel(calls.size(), threads, [&](std::size_t k) { ++calls[k]; });
    for (std::size_t k = 0; k < calls.size(); ++k) {
      EXPECT_EQ(calls[k], 1) << "index " << k << ", " << threads << " threads";
    }
  }
}

TEST(ForEachInParallel, NothingToDoAndMoreThreadsThanTasksAreFine) {
  std::atomic<int> calls{0};
  for_each_in_parallel(0, 4, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
  for_each_in_parallel(1, 8, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 1);
}

TEST(ForEachInParallel, TheFirstFailureStopsLaterTasksAndIsRethrown) {
  std::atomic<int> calls{0};
  // One thread takes the indices in order, so every index after the failing one is skipped.
  EXPECT_THROW(for_each_in_parallel(100, 1,
                                    [&](std::size_t k) {
                                      ++calls;
                                      if (k == 3) throw std::runtime_error("task 3 failed");
                                    }),
               std::runtime_error);
  EXPECT_EQ(calls, 4);
}

}  // namespace
}  // namespace abcirl

#include <gtest/gtest.h>

#include <abcirl/analysis/bandwidth_sweep.h>

namespace abcirl {
namespace {

TEST(BandwidthSweep, RelativeBandwidthOfEachKernelFamily) {
  using Bandwidth = std::pair<std::string, double>;
  EXPECT_EQ(relative_bandwidth("grid/exponential:gamma=20"), (Bandwidth{"exponential", 0.5}));
  EXPECT_EQ(relative_bandwidth("grid/exponential"), (Bandwidth{"exponential", 1.0}));
  EXPECT_EQ(relative_bandwidth("grid/gaussian:bandwidth=4"), (Bandwidth{"gaussian", 4.0}));
  EXPECT_EQ(relative_bandwidth("grid/gaussian-variance"), (Bandwidth{"gaussian-variance", 1.0}));
  EXPECT_FALSE(relative_bandwidth("likelihood").has_value());
}

TEST(BandwidthSweep, GridMethodsByFamilyInIncreasingBandwidth) {
  ExperimentResults sweep;
  sweep.methods = {"grid/exponential:gamma=1", "grid/exponential:gamma=100",
                   "windowed:w=5/exponential", "grid/gaussian:bandwidth=2", "likelihood"};
  for (const std::string& method : sweep.methods) {
    R2Record row;
    row.method = method;
    sweep.r2.push_back(row);
  }
  const auto families = sweep_methods(sweep);
  ASSERT_EQ(families.size(), 2u);
  using Entry = std::pair<double, std::string>;
  EXPECT_EQ(families.at("exponential"), (std::vector<Entry>{{0.1, "grid/exponential:gamma=100"},
                                                            {10.0, "grid/exponential:gamma=1"}}));
  EXPECT_EQ(families.at("gaussian"), (std::vector<Entry>{{2.0, "grid/gaussian:bandwidth=2"}}));
}

}  // namespace
}  // namespace abcirl

#include <gtest/gtest.h>

#include "method_fixtures.h"
#include <abcirl/analysis/bandwidth_sweep.h>

namespace abcirl {
namespace {

TEST(BandwidthSweep, RelativeBandwidthOfEachKernelFamily) {
  using Bandwidth = std::pair<std::string, double>;
  EXPECT_EQ(relative_bandwidth(testing::grid_exponential(20.0)), (Bandwidth{"exponential", 0.5}));
  EXPECT_EQ(relative_bandwidth(testing::grid_exponential()), (Bandwidth{"exponential", 1.0}));
  EXPECT_EQ(relative_bandwidth(testing::gaussian_method("gaussian", 4.0)),
            (Bandwidth{"gaussian", 4.0}));
  EXPECT_EQ(relative_bandwidth(testing::gaussian_method("gaussian-variance")),
            (Bandwidth{"gaussian-variance", 1.0}));
  // The width is relative to the kernel's own default, as the description records it.
  MethodDescription other_default = testing::grid_exponential(20.0);
  other_default.kernel_parameters[0].default_value = 40.0;
  EXPECT_EQ(relative_bandwidth(other_default), (Bandwidth{"exponential", 2.0}));
  EXPECT_FALSE(relative_bandwidth(testing::bare_method("likelihood")).has_value());
}

TEST(BandwidthSweep, GridMethodsByFamilyInIncreasingBandwidth) {
  ExperimentResults sweep;
  sweep.method_descriptions = {testing::grid_exponential(1.0), testing::grid_exponential(100.0),
                               testing::windowed_exponential(),
                               testing::gaussian_method("gaussian", 2.0),
                               testing::bare_method("likelihood")};
  for (const MethodDescription& method : sweep.method_descriptions) {
    sweep.methods.push_back(method.label);
  }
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

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <abcirl/abc/scheme.h>
#include <abcirl/analysis/method_comparison.h>
#include <abcirl/experiments/methods.h>
#include <abcirl/report/labels.h>

namespace abcirl::report {
namespace {

// The description the runner writes into experiment.json for `label`: parsed once by the
// registry, then described (experiments/src/methods.cpp).
MethodDescription described(const std::string& label) {
  register_all_methods();
  return describe_methods({SchemeRegistry::instance().parse(label, "test")}, false).front();
}

TEST(MethodAlias, NamesTheSchemeKernelAndParameterValuesOfEveryBuiltInMethod) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"grid/exponential", "G-E10"},
      {"grid/exponential:gamma=2.5", "G-E2.5"},
      {"grid/exponential:gamma=100", "G-E100"},
      {"grid/gaussian", "G-G"},
      {"grid/gaussian:bandwidth=1", "G-G"},  // the default, given: the same kernel
      {"grid/gaussian:bandwidth=0.25", "G-Gx0.25"},
      {"grid/gaussian-variance:bandwidth=4", "G-GVx4"},
      {"windowed:w=5/exponential", "W5-E10"},
      {"windowed:w=5/gaussian-variance", "W5-GV"},
      // An integer parameter keeps its digits (not "1e+05").
      {"windowed:w=100000/gaussian", "W100000-G"},
      {"smc/exponential", "SMC-E10"},
      {"fitted-exponential", "FE"},
      {"fitted-exponential:first=10", "FE"},
      {"likelihood", "LIK"},
  };
  for (const auto& [label, alias] : cases) {
    EXPECT_EQ(method_alias(described(label)), alias) << label;
  }
  MethodDescription mle = describe_methods({}, true).front();
  EXPECT_EQ(method_alias(mle), "MLE");
}

TEST(MethodAlias, ReadsTheTypedDescriptionNotTheLabelText) {
  MethodDescription method = described("grid/exponential:gamma=3");
  method.label = "a label that names no scheme";
  EXPECT_EQ(method_alias(method), "G-E3");
  method.kernel_parameters.front().value = 30.0;
  EXPECT_EQ(method_alias(method), "G-E30");
  // A kernel or scheme without a short form keeps the label.
  method.kernel = "cauchy";
  EXPECT_EQ(method_alias(method), method.label);
  method = described("grid/gaussian");
  method.scheme = "other";
  EXPECT_EQ(method_alias(method), "grid/gaussian");
}

TEST(MethodAlias, BaselinesHaveFixedAliasesAndUndescribedMethodsKeepTheirLabel) {
  const std::vector<MethodDescription> descriptions = {described("windowed:w=5/gaussian")};
  EXPECT_EQ(method_alias(descriptions, "windowed:w=5/gaussian"), "W5-G");
  EXPECT_EQ(method_alias(descriptions, kUniformBaseline), "U");
  EXPECT_EQ(method_alias(descriptions, kPriorPredictiveBaseline), "PP");
  EXPECT_EQ(method_alias(descriptions, kOracleBaseline), "OR");
  EXPECT_EQ(method_alias(descriptions, kTrueControllerBaseline), "TC");
  EXPECT_EQ(method_alias(descriptions, "grid/gaussian"), "grid/gaussian");
}

}  // namespace
}  // namespace abcirl::report

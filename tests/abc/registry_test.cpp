#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/abc/grid_schemes.h>
#include <abcirl/abc/kernels.h>
#include <abcirl/abc/scheme.h>
#include <abcirl/core/error.h>

namespace abcirl {
namespace {

using ::testing::HasSubstr;

// A kernel written the way docs/extending.md describes: one class, one registration line.
class TriangularKernel : public Kernel {
 public:
  explicit TriangularKernel(double width) : width_(width) {}
  void log_weights(const Eigen::VectorXd& distances, Eigen::VectorXd& out) const override {
    out = (1.0 - distances.array() / width_).max(1e-300).log();
  }

 private:
  double width_;
};

TEST(Registry, ARegisteredKernelBecomesAMethodOfEveryKernelScheme) {
  register_builtin_methods();
  KernelRegistry::instance().add("test-triangular", "a test kernel", [](const Spec& spec) {
    return std::make_unique<TriangularKernel>(spec.number("width", 0.5, 0.0, 10.0, true));
  });
  const std::vector<std::string> methods = SchemeRegistry::instance().default_methods();
  // Default methods carry canonical labels: every parameter, defaults included.
  EXPECT_NE(std::find(methods.begin(), methods.end(), "grid/test-triangular:width=0.5"),
            methods.end());
  EXPECT_NE(std::find(methods.begin(), methods.end(), "windowed:w=5/test-triangular:width=0.5"),
            methods.end());
  EXPECT_EQ(SchemeRegistry::instance().parse("grid/test-triangular:width=2", "test").label(),
            "grid/test-triangular:width=2");
  EXPECT_NE(SchemeRegistry::instance().create("grid/test-triangular:width=2", "test"), nullptr);
}

TEST(Registry, CanonicalLabelsFillInDefaults) {
  register_builtin_methods();
  const SchemeRegistry& registry = SchemeRegistry::instance();
  EXPECT_EQ(registry.parse("grid/exponential", "t").label(), "grid/exponential:gamma=10");
  EXPECT_EQ(registry.parse("grid/exponential:gamma=10.0", "t").label(),
            "grid/exponential:gamma=10");
  EXPECT_EQ(registry.parse("windowed/gaussian", "t").label(), "windowed:w=5/gaussian");
  EXPECT_EQ(registry.parse("windowed:w=3/exponential:gamma=2.5", "t").label(),
            "windowed:w=3/exponential:gamma=2.5");
  // The parsed spec builds the scheme again without parsing text.
  const MethodSpec method = registry.parse("windowed:w=3/exponential:gamma=2.5", "t");
  EXPECT_EQ(method.scheme().name(), "windowed");
  EXPECT_EQ(method.kernel(), "exponential:gamma=2.5");
  EXPECT_NE(registry.create(method), nullptr);
  // The default list is in canonical form, so it equals its own parse.
  for (const std::string& label : registry.default_methods()) {
    EXPECT_EQ(registry.parse(label, "t").label(), label);
  }
}

void expect_input_error(const std::string& method, const std::vector<std::string>& parts) {
  register_builtin_methods();
  SCOPED_TRACE("method " + method);
  const std::string message =
      testing::input_error_of([&] { SchemeRegistry::instance().create(method, "--method"); });
  for (const std::string& part : parts) EXPECT_THAT(message, HasSubstr(part));
}

TEST(Registry, BadMethodsAreRefusedWithTheValue) {
  expect_input_error("grid/exponential:gamma=0", {"--method", "exponential:gamma", "0", "> 0"});
  expect_input_error("grid/exponential:gamma=-3", {"-3"});
  expect_input_error("grid/exponential:gamma=abc", {"'abc'", "finite number"});
  expect_input_error("grid/exponential:gama=3", {"gama", "one of: gamma"});
  expect_input_error("grid/no-such-kernel", {"'no-such-kernel'", "exponential"});
  expect_input_error("grid", {"a kernel"});
  expect_input_error("no-such-scheme/exponential", {"'no-such-scheme'", "grid", "smc"});
  expect_input_error("windowed:w=0/gaussian", {"windowed:w", "1.."});
  expect_input_error("grid/gaussian:s=2", {"gaussian:s", "expected one of: bandwidth"});
  expect_input_error("grid/gaussian:bandwidth=0", {"gaussian:bandwidth", "0", "> 0"});
}

}  // namespace
}  // namespace abcirl

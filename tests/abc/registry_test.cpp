#include <algorithm>
#include <iterator>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_support.h"
#include <abcirl/abc/builtin_kernels.h>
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

// Restores the process-wide registries when a test that registers a kernel ends, so the
// kernel does not leak into the tests that run after it in the same process.
class RegistryRestorer {
 public:
  RegistryRestorer() {
    register_builtin_methods();
    kernels_ = KernelRegistry::instance();
    schemes_ = SchemeRegistry::instance();
  }
  ~RegistryRestorer() {
    KernelRegistry::instance() = kernels_;
    SchemeRegistry::instance() = schemes_;
  }
  RegistryRestorer(const RegistryRestorer&) = delete;
  RegistryRestorer& operator=(const RegistryRestorer&) = delete;

 private:
  KernelRegistry kernels_;
  SchemeRegistry schemes_;
};

void add_triangular_kernel() {
  KernelRegistry::instance().add("test-triangular", "a test kernel", [](const Spec& spec) {
    return std::make_unique<TriangularKernel>(spec.number("width", 0.5, 0.0, 10.0, true));
  });
}

// docs/extending.md: a new kernel joins the default method list once, as the study's scheme
// with it, under a label that names it; nothing else in the list changes.
TEST(Registry, ARegisteredKernelJoinsTheDefaultListOnceUnderItsName) {
  const RegistryRestorer restorer;
  const std::vector<std::string> before = SchemeRegistry::instance().default_methods();
  add_triangular_kernel();
  const std::vector<std::string> after = SchemeRegistry::instance().default_methods();
  std::vector<std::string> sorted_after = after, sorted_before = before;
  std::sort(sorted_after.begin(), sorted_after.end());
  std::sort(sorted_before.begin(), sorted_before.end());
  std::vector<std::string> added;
  std::set_difference(sorted_after.begin(), sorted_after.end(), sorted_before.begin(),
                      sorted_before.end(), std::back_inserter(added));
  EXPECT_EQ(added, std::vector<std::string>{"grid/test-triangular:width=0.5"});
  EXPECT_EQ(after.size(), before.size() + 1);
  // The methods already listed keep their order.
  std::vector<std::string> kept;
  for (const std::string& method : after) {
    if (method != added.front()) kept.push_back(method);
  }
  EXPECT_EQ(kept, before);
  EXPECT_EQ(SchemeRegistry::instance().parse("grid/test-triangular:width=2", "test").label(),
            "grid/test-triangular:width=2");
  EXPECT_NE(SchemeRegistry::instance().create("grid/test-triangular:width=2", "test"), nullptr);
  // Every kernel-using scheme accepts it when a label names it.
  EXPECT_EQ(SchemeRegistry::instance().parse("windowed:w=3/test-triangular", "test").label(),
            "windowed:w=3/test-triangular:width=0.5");
}

TEST(Registry, ATestKernelLeavesTheRegistryAsItFoundIt) {
  register_builtin_methods();
  const std::vector<std::string> before = SchemeRegistry::instance().default_methods();
  {
    const RegistryRestorer restorer;
    add_triangular_kernel();
  }
  EXPECT_EQ(SchemeRegistry::instance().default_methods(), before);
  EXPECT_THROW((void)KernelRegistry::instance().parse("test-triangular", "test"), InputError);
}

// The typed description of a method: each parameter with its value and its default.
TEST(Registry, AParsedMethodCarriesItsParametersWithTheirDefaults) {
  register_builtin_methods();
  const MethodSpec method =
      SchemeRegistry::instance().parse("windowed:w=3/gaussian:bandwidth=2", "test");
  EXPECT_EQ(method.scheme().name(), "windowed");
  const std::vector<SpecParameter> scheme = method.scheme().parameters();
  ASSERT_EQ(scheme.size(), 1u);
  EXPECT_EQ(scheme[0].key, "w");
  EXPECT_EQ(scheme[0].value, "3");
  EXPECT_EQ(scheme[0].default_value, "5");
  ASSERT_NE(method.kernel_spec(), nullptr);
  EXPECT_EQ(method.kernel_spec()->name(), "gaussian");
  const std::vector<SpecParameter> kernel = method.kernel_spec()->parameters();
  ASSERT_EQ(kernel.size(), 1u);
  EXPECT_EQ(kernel[0].key, "bandwidth");
  EXPECT_EQ(kernel[0].value, "2");
  EXPECT_EQ(kernel[0].default_value, "1");
  // A parameter left out of the label (the bandwidth at its default) is still described.
  const MethodSpec plain = SchemeRegistry::instance().parse("grid/gaussian", "test");
  ASSERT_EQ(plain.kernel_spec()->parameters().size(), 1u);
  EXPECT_EQ(plain.kernel_spec()->parameters()[0].value, "1");
  EXPECT_EQ(SchemeRegistry::instance().parse("fitted-exponential", "test").kernel_spec(), nullptr);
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

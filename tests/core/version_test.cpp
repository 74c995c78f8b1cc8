#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <abcirl/core/version.h>

namespace abcirl {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// The build configuration that results record (docs/formats.md) must describe the binary that
// wrote them. This test is compiled with the same flags as the libraries (abcirl_options), so
// the compiler's own macros say what the recorded text has to contain.
TEST(Version, BuildConfigurationNamesTheCompilerAndTheIsaOfThisBuild) {
  const std::string build(build_configuration());
#if defined(__clang__)
  EXPECT_THAT(build, HasSubstr("Clang " + std::to_string(__clang_major__) + "." +
                               std::to_string(__clang_minor__)));
#elif defined(__GNUC__)
  EXPECT_THAT(build,
              HasSubstr("GNU " + std::to_string(__GNUC__) + "." + std::to_string(__GNUC_MINOR__) +
                        "." + std::to_string(__GNUC_PATCHLEVEL__)));
#endif
#if defined(__AVX512F__)
  EXPECT_THAT(build, HasSubstr("ISA -march=x86-64-v4"));
#elif defined(__AVX2__)
  EXPECT_THAT(build, HasSubstr("ISA -march=x86-64-v3"));
#else
  EXPECT_THAT(build, HasSubstr("ISA portable"));
#endif
#if defined(NDEBUG)
  EXPECT_THAT(build, HasSubstr("-DNDEBUG"));
#else
  EXPECT_THAT(build, Not(HasSubstr("-DNDEBUG")));
#endif
}

TEST(Version, TheVersionCarriesTheSourceFingerprint) {
  const std::string fingerprint(source_fingerprint());
  EXPECT_EQ(fingerprint.size(), 16u);
  EXPECT_THAT(std::string(version()), HasSubstr("+src." + fingerprint));
}

}  // namespace
}  // namespace abcirl

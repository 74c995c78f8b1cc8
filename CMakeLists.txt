cmake_minimum_required(VERSION 3.25)
project(abcirl VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the main command's timings in docs/performance.md assume it.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ABCIRL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ABCIRL_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(ABCIRL_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(ABCIRL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/third_party/cmake")
include(AbcirlOptions)

# Every dependency is a Debian package listed in third_party/README.md; nothing is downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
# The compressed per-step tables (docs/formats.md): Debian's libzstd-dev, found by pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

# Layering (CONTRIBUTING.md; checked by scripts/check-layering.sh): core -> world ->
# controllers -> {abc, likelihood}, numerics beside core (used from controllers up);
# likelihood_scheme (the likelihood as an ABC scheme) and switching sit on abc and likelihood,
# analysis on abc; experiments/ on analysis, likelihood_scheme and switching, reports/ on
# analysis and controllers. No library links one above it.
add_subdirectory(libs/core)
add_subdirectory(libs/numerics)
add_subdirectory(libs/world)
add_subdirectory(libs/controllers)
add_subdirectory(libs/abc)
add_subdirectory(libs/likelihood)
add_subdirectory(libs/likelihood_scheme)
add_subdirectory(libs/switching)
add_subdirectory(libs/results)
add_subdirectory(libs/evaluation)
add_subdirectory(libs/closed_loop)
add_subdirectory(analysis)
add_subdirectory(experiments)
add_subdirectory(reports)

if(ABCIRL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ABCIRL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(ABCIRL_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# Google Benchmark programs for the hot paths: measurements, never pass/fail tests.
# Built only with -DABCIRL_BUILD_BENCHMARKS=ON. Figures, and how to read them: docs/performance.md.
# Whole-pipeline timing is pipeline.sh, not a benchmark.
find_package(benchmark REQUIRED)

# abcirl_add_benchmark(<name> SOURCES ... LIBS ...): one benchmark executable. abcirl_options
# brings the warnings and the vector-math flags (AbcirlPerformance.cmake), so the benchmarks
# measure the code exactly as the experiments build it.
function(abcirl_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark_main abcirl_options)
endfunction()

# (a) boundary fields of one ABC step, fast against reference.
abcirl_add_benchmark(field_benchmark SOURCES field_benchmark.cpp LIBS abcirl::abc)
# (b) one ABC step and (c) one whole ABC run with the three grid schemes.
abcirl_add_benchmark(abc_benchmark SOURCES abc_benchmark.cpp LIBS abcirl::abc)
# The ABC part of the full reproduction: 120 runs on all cores (several seconds).
abcirl_add_benchmark(study_benchmark SOURCES study_benchmark.cpp LIBS abcirl::abc Threads::Threads)
# (d) one pooled maximum-likelihood fit.
abcirl_add_benchmark(likelihood_benchmark SOURCES likelihood_benchmark.cpp
  LIBS abcirl::likelihood_scheme)
# (e) the reference posterior of the calibration metrics.
abcirl_add_benchmark(calibration_benchmark SOURCES calibration_benchmark.cpp
  LIBS abcirl::likelihood)
# (f) the unlabelled switching fit of one run (docs/switching.md).
abcirl_add_benchmark(switching_benchmark SOURCES switching_benchmark.cpp LIBS abcirl::switching)
# (g) the switching fit on runs of a takeover rule unlike the study's (docs/switching.md).
abcirl_add_benchmark(switching_rules_benchmark SOURCES switching_rules_benchmark.cpp
  LIBS abcirl::switching)

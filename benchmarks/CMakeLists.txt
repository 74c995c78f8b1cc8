# Google Benchmark programs for the hot paths (STYLE.md 8); not tests, never pass/fail.
# Built only with -DABCIRL_BUILD_BENCHMARKS=ON; figures and how to read them: docs/performance.md.
find_package(benchmark REQUIRED)

# abcirl_add_benchmark(<name> SOURCES ... LIBS ...): one benchmark executable.
function(abcirl_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark_main abcirl_options)
endfunction()

abcirl_add_benchmark(field_benchmark SOURCES field_benchmark.cpp LIBS abcirl::abc)
abcirl_add_benchmark(abc_benchmark SOURCES abc_benchmark.cpp LIBS abcirl::abc)

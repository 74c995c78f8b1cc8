# libFuzzer targets for every reader of outside input. scripts/fuzz.sh builds them in a
# build folder of their own and runs each for a bounded time:
#
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
#         -DABCIRL_BUILD_FUZZERS=ON -DABCIRL_BUILD_TESTS=OFF
#   cmake --build build-fuzz --target fuzz_trajectory_reader fuzz_config_reader \
#     fuzz_path_name fuzz_run_sidecar
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ABCIRL_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ in a build folder of its own")
endif()

# The readers live in the libraries, so the libraries must be instrumented too: coverage for
# libFuzzer's guidance (fuzzer-no-link) and ASan/UBSan to turn a silent overflow into a report.
# -fno-sanitize-recover makes every UBSan finding fatal, so the fuzzer counts it as a crash.
# Added to abcirl_options, which every abcirl target links, and only in this build.
# -Wno-pass-failed: the instrumentation keeps clang from vectorising the loops that ask for it
# (`#pragma omp simd` in libs/likelihood), and clang reports that as a warning; it says nothing
# about the code, and speed does not matter here.
set(ABCIRL_FUZZ_SANITIZERS address,undefined)
target_compile_options(abcirl_options INTERFACE
  -fsanitize=fuzzer-no-link,${ABCIRL_FUZZ_SANITIZERS} -fno-sanitize-recover=all
  -fno-omit-frame-pointer -g1 -Wno-pass-failed)
target_link_options(abcirl_options INTERFACE -fsanitize=${ABCIRL_FUZZ_SANITIZERS})

# abcirl_add_fuzzer(<name> SOURCE <file> LIBS ...): one libFuzzer executable.
function(abcirl_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCE})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} abcirl_options)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${ABCIRL_FUZZ_SANITIZERS})
endfunction()

abcirl_add_fuzzer(fuzz_trajectory_reader SOURCE trajectory_reader_fuzzer.cpp LIBS abcirl::world)
abcirl_add_fuzzer(fuzz_config_reader SOURCE config_reader_fuzzer.cpp LIBS abcirl::experiments)
abcirl_add_fuzzer(fuzz_path_name SOURCE path_name_fuzzer.cpp LIBS abcirl::core)
abcirl_add_fuzzer(fuzz_run_sidecar SOURCE run_sidecar_fuzzer.cpp LIBS abcirl::experiments)

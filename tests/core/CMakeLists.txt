# abcirl::core: atomic output, compressed files, CSV reading, number formatting, the parallel
# loop, version and build configuration.
abcirl_add_test(core_tests
  SOURCES atomic_file_test.cpp compressed_file_test.cpp csv_test.cpp format_test.cpp
          ownership_test.cpp parallel_test.cpp path_name_test.cpp version_test.cpp
  LIBS abcirl::core)

# The fuzzers' seed and regression inputs (tests/data/fuzz/), replayed through the readers in
# every build of the suite (Release and sanitizers), so an input that once crashed a reader
# fails here even where clang and libFuzzer are not at hand.
abcirl_add_test(fuzz_corpus_tests
  SOURCES fuzz_corpus_test.cpp
  LIBS abcirl::experiments)

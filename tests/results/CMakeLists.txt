# abcirl::results: reading a results folder back, and the run folder and file names.
abcirl_add_test(results_tests
  SOURCES load_results_test.cpp
  LIBS abcirl::results)

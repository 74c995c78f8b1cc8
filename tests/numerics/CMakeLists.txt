# abcirl::numerics: the fast exponentials against libm, log-sum-exp, normalisation, lane sums,
# sample statistics.
abcirl_add_test(numerics_tests
  SOURCES fast_exp_test.cpp sums_test.cpp statistics_test.cpp
  LIBS abcirl::numerics)

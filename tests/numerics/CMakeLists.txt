# abcirl::numerics: the fast exponentials against libm, log-sum-exp, normalisation, lane sums.
abcirl_add_test(numerics_tests
  SOURCES fast_exp_test.cpp sums_test.cpp
  LIBS abcirl::numerics)

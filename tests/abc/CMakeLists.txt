abcirl_add_test(abc_tests
  SOURCES fixture_posteriors_test.cpp forecast_test.cpp registry_test.cpp schemes_test.cpp
          smc_scheme_test.cpp smc_subsample_scheme_test.cpp lattice_likelihood_test.cpp
  LIBS abcirl::abc abcirl::numerics)
# The default smc against a brute-force posterior, on data from the LMDP policy (libs/likelihood)
# and from the RL controller.
abcirl_add_test(smc_exact_target_tests
  SOURCES smc_exact_target_test.cpp
  LIBS abcirl::abc abcirl::likelihood)

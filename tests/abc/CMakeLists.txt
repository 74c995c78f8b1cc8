abcirl_add_test(abc_tests
  SOURCES fixture_posteriors_test.cpp forecast_test.cpp registry_test.cpp schemes_test.cpp
    smc_scheme_test.cpp
  LIBS abcirl::abc abcirl::numerics)

abcirl_add_test(likelihood_tests
  SOURCES lmdp_samples.cpp lmdp_likelihood_test.cpp pooled_mle_test.cpp
          reference_posterior_test.cpp apf_reference_posterior_test.cpp long_run_covariance_test.cpp
          profile_grid_test.cpp field_bank_test.cpp isa_variants_test.cpp
  LIBS abcirl::likelihood abcirl::numerics)

abcirl_add_test(likelihood_scheme_tests
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/../likelihood/lmdp_samples.cpp likelihood_scheme_test.cpp
  LIBS abcirl::likelihood_scheme abcirl::numerics)

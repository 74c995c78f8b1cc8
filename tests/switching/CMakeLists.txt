abcirl_add_test(switching_tests
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/../likelihood/lmdp_samples.cpp switching_samples.cpp
          chain_test.cpp semi_markov_test.cpp takeover_rule_test.cpp weighted_lmdp_test.cpp attribution_test.cpp switching_fit_test.cpp
          unknown_rule_test.cpp
  LIBS abcirl::switching)
target_include_directories(switching_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../likelihood)

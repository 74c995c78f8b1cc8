abcirl_add_test(experiments_tests
  SOURCES config_test.cpp batch_test.cpp calibration_test.cpp cli_test.cpp interrupt_test.cpp
          ownership_test.cpp safety_test.cpp closed_loop_test.cpp
  LIBS abcirl::experiments)
add_dependencies(experiments_tests abcirl)
target_compile_definitions(experiments_tests PRIVATE
  ABCIRL_EXECUTABLE="$<TARGET_FILE:abcirl>"
  ABCIRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

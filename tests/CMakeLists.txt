include(GoogleTest)

# Shared test utilities: tolerance comparisons, fixture paths and the fixture run, InputError
# messages, text edits and folder snapshots.
add_library(abcirl_test_support support/test_support.cpp)
target_include_directories(abcirl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(abcirl_test_support PUBLIC abcirl::world GTest::gtest PRIVATE abcirl_options)
target_compile_definitions(abcirl_test_support PUBLIC
  ABCIRL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# abcirl_add_test(<name> SOURCES ... LIBS ...): one GoogleTest executable, tests discovered.
function(abcirl_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE abcirl_test_support ${ARG_LIBS} GTest::gtest_main
                                        abcirl_options)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# One folder per library, mirroring libs/.
foreach(folder core numerics world controllers abc likelihood likelihood_scheme switching results
               evaluation analysis experiments reports)
  add_subdirectory(${folder})
endforeach()

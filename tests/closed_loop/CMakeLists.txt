abcirl_add_test(closed_loop_tests
  SOURCES closed_loop_test.cpp
  LIBS abcirl::closed_loop)

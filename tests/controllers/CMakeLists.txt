abcirl_add_test(controllers_tests
  SOURCES fields_test.cpp controllers_test.cpp boundary_fields_test.cpp
  LIBS abcirl::controllers)

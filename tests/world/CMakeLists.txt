abcirl_add_test(world_tests
  SOURCES geometry_test.cpp obstacles_test.cpp simulation_test.cpp trajectory_io_test.cpp
  LIBS abcirl::world)

# abcirl::world: the task of docs/model.md section 1 (obstacles, goals, step order, trajectories).
abcirl_add_library(world
  SOURCES src/geometry.cpp src/obstacles.cpp src/simulation.cpp src/trajectory.cpp
          src/trajectory_io.cpp
  PUBLIC abcirl::core Eigen3::Eigen)

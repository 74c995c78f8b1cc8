# abcirl::controllers: fields and value (docs/model.md 2), the APF, RL (one-step LMDP) and switching
# controllers (docs/model.md 3), the study's parameter grid (docs/model.md 4), and the batched boundary-state field evaluation they share with
# ABC and the likelihood baseline.
abcirl_add_library(controllers
  SOURCES src/apf_controller.cpp src/boundary_fields.cpp src/fields.cpp src/rl_controller.cpp
          src/study_grid.cpp src/switching_controller.cpp
  PUBLIC abcirl::world
  PRIVATE abcirl::numerics)
# rl_heading's lane-wise minimum uses `omp simd` (src/rl_controller.cpp): -fopenmp-simd lets the
# compiler vectorise it and links no OpenMP runtime.
target_compile_options(abcirl_controllers PRIVATE -fopenmp-simd)

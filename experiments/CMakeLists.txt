# The experiment runner: configs in, result tables out (docs/formats.md). A library, so that
# tests drive it directly, and the `abcirl` command on top.
abcirl_add_library(experiments
  SOURCES src/assembly.cpp src/attribution.cpp src/batch.cpp src/calibration_rows.cpp
          src/commands.cpp src/config.cpp src/methods.cpp src/pooled_mle.cpp
          src/run_pipeline.cpp src/run_store.cpp
  PUBLIC abcirl::evaluation abcirl::results abcirl::switching
  PRIVATE abcirl::likelihood abcirl::likelihood_scheme nlohmann_json::nlohmann_json Threads::Threads)

add_executable(abcirl src/main.cpp)
target_link_libraries(abcirl PRIVATE abcirl::experiments CLI11::CLI11 abcirl_options)

# abcirl::results: the result tables of docs/formats.md, the one door between the toolkit and
# whoever reads its results (the study's analysis and report, a user's scripts): each table's
# rows as records, its columns defined once for its writer and its reader, the names of run
# folders and per-method files, the loader of a whole results folder, and the reading of its
# files verified against the checksums its sidecars record.
abcirl_add_library(results
  SOURCES src/demonstrator_estimates.cpp src/experiment_table.cpp src/load_results.cpp src/method_description.cpp src/naming.cpp src/verified_files.cpp
  PUBLIC abcirl::world
  PRIVATE nlohmann_json::nlohmann_json)

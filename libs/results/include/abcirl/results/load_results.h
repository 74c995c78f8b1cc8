#pragma once

#include <filesystem>

#include <abcirl/results/records.h>

namespace abcirl {

/// Reads every experiment folder (a subfolder with an experiment.json of kind "experiment")
/// of `root` into the records of abcirl/results/records.h. Throws InputError naming the file
/// (and line, for a table) when the folder is missing, holds no experiment, or a table is
/// missing or malformed.
ResultSet load_results(const std::filesystem::path& root);

}  // namespace abcirl

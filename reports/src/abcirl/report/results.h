#pragma once

#include <filesystem>
#include <string>

#include <abcirl/analysis/method_labels.h>
#include <abcirl/analysis/result_records.h>

namespace abcirl::report {

// Reading the result tables of docs/formats.md into the records of
// abcirl/analysis/result_records.h.

/// Reads every experiment folder (a subfolder with an experiment.json of kind "experiment")
/// of `root`. Throws InputError naming the file (and line, for a table) when the folder is
/// missing, holds no experiment, or a table is missing or malformed.
ResultSet load_results(const std::filesystem::path& root);

/// Run folder name "ai<k>-set<NN>" (docs/formats.md).
std::string run_folder_name(int ai, long long set);

/// a < b with digit runs compared as numbers ("experiment2" before "experiment10").
bool natural_less(const std::string& a, const std::string& b);

}  // namespace abcirl::report

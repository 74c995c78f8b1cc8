#pragma once

#include <filesystem>
#include <string>

#include <abcirl/analysis/method_labels.h>
#include <abcirl/analysis/result_records.h>
#include <abcirl/core/csv.h>

namespace abcirl::report {

// Reading the result tables of docs/formats.md into the records of
// abcirl/analysis/result_records.h.

/// Reads every experiment folder (a subfolder with an experiment.json of kind "experiment")
/// of `root`. Throws InputError naming the file (and line, for a table) when the folder is
/// missing, holds no experiment, or a table is missing or malformed.
ResultSet load_results(const std::filesystem::path& root);

/// The text of `file`, a file of a results folder (a table at its top, or a file of one of its
/// run folders runs/<run>/), once its bytes match the checksum that the folder's sidecars
/// record: experiment.json's "files" for a table; for a run's file its run.json's "files",
/// with that run.json matching experiment.json's "run_sidecars" (timings.csv, wall-clock, has
/// no checksum). So the report reads one consistent batch. Throws InputError naming the file
/// when it differs (cut short, edited, or left by a rerun that did not finish) or when no
/// checksum is recorded for it.
std::string read_verified(const std::filesystem::path& file);

/// Throws as read_verified() does unless `checksum` (core fingerprint() of the text read from
/// `file`) is what its sidecars record.
void verify_checksum(const std::filesystem::path& file, const std::string& checksum);

/// read_verified() parsed as CSV.
CsvTable read_verified_table(const std::filesystem::path& file);

/// Throws InputError naming the first run folder listed by `folder`'s experiment.json whose
/// run.json is not the one the tables were assembled from (a rerun replaced it, or it is
/// missing): the folder mixes two batches.
void verify_run_folders(const std::filesystem::path& folder);

/// Run folder name "ai<k>-set<NN>" (docs/formats.md).
std::string run_folder_name(int ai, long long set);

/// a < b with digit runs compared as numbers ("experiment2" before "experiment10").
bool natural_less(const std::string& a, const std::string& b);

}  // namespace abcirl::report

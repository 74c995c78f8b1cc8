#pragma once

// Reading the files of a results folder only once they match the checksums its sidecars record
// (docs/formats.md, "The report folder"): a reader never mixes two batches, nor reads a table
// cut short or edited.

#include <filesystem>
#include <string>
#include <vector>

#include <abcirl/core/csv.h>

namespace abcirl {

/// The text of `file`, a file of a results folder (a table at its top, or a file of one of its
/// run folders runs/<run>/), once its bytes match the checksum that the folder's sidecars
/// record: experiment.json's "files" for a table; for a run's file its run.json's "files",
/// with that run.json matching experiment.json's "run_sidecars" (timings.csv, wall-clock, has
/// no checksum). Throws InputError naming the file when it differs (cut short, edited, or left
/// by a rerun that did not finish) or when no checksum is recorded for it.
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

/// The run folders that `folder`'s experiment.json lists, in run order, once verified as
/// verify_run_folders() does.
std::vector<std::string> listed_runs(const std::filesystem::path& folder);

/// The experiment's table `name` (for example "r2.csv"): the table of that name in each run
/// folder that `folder`'s experiment.json lists, in run order, each verified
/// (read_verified_table()), as one table named <folder>/runs/*/<name> whose rows name their own
/// files (docs/formats.md, "Results folders": no table is stored twice).
CsvTable read_run_tables(const std::filesystem::path& folder, const std::string& name);

/// True when the run folders that `folder`'s experiment.json lists store a table `name` (the
/// first run folder holds it, plain or compressed): tables that some kinds of experiment write.
bool stores_run_tables(const std::filesystem::path& folder, const std::string& name);

}  // namespace abcirl

#pragma once

// Reading the files of a results folder only once they match the checksums its sidecars record
// (docs/formats.md, "The report folder"): a reader never mixes two batches, nor reads a table
// cut short or edited.

#include <filesystem>
#include <string>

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

}  // namespace abcirl

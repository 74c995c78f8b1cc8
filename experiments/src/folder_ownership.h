#pragma once

// Who owns the files of a results folder (docs/formats.md, "What the runner refuses"): the
// batch a folder belongs to, the record of the top-level files abcirl wrote, and the run
// folders it may replace or remove. Nothing that someone else wrote, or edited since, is
// overwritten or removed. Private to the experiments library.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <abcirl/core/ownership.h>

namespace abcirl {

/// The record of the files abcirl wrote at the top of a results folder (core/ownership.h).
inline constexpr const char* kResultsRecord = ".abcirl-owned";

/// Every file abcirl writes at the top of a results folder: the tables, held_out.csv and
/// experiment.json.
std::vector<std::string> top_level_files();

/// The record of `out`: its .abcirl-owned, or, for a folder written before records existed,
/// the one its experiment.json implies when that parses as abcirl's sidecar and every table
/// checksum it records ("files") matches the table on disk. nullopt when neither. Throws
/// InputError naming a record that exists but is damaged or edited.
std::optional<OwnershipRecord> results_record(const std::filesystem::path& out);

/// Who a results folder belongs to: the batch's kind, name and run list. Reruns of one
/// experiment (another config value, code version or output option) keep it and may update
/// the folder; anything else is another batch's folder.
struct FolderOwner {
  std::string kind;
  std::string name;
  std::vector<std::string> runs;
  bool operator==(const FolderOwner&) const = default;
};

/// The owner that `out`'s experiment.json records when `record` vouches for it (else that of
/// its first complete run folder of abcirl's); nullopt for a folder without abcirl results.
std::optional<FolderOwner> recorded_owner(const std::filesystem::path& out,
                                          const OwnershipRecord* record);

/// Throws UsageError unless `out` may receive the results of `owner`: it holds no other
/// batch's results (unless `replace`), and no top-level file that abcirl did not write or that
/// was edited since (core foreign_file_problem()), whatever `replace` says: --replace replaces
/// another batch of abcirl's, never someone's file.
void check_folder_owner(const std::filesystem::path& out, const FolderOwner& owner, bool replace);

/// Why `folder` (a run folder under <results>/runs/) is not one that abcirl may replace or
/// remove, or nullopt when it may: it is empty, or every file in it is one that abcirl writes
/// in a run folder (docs/formats.md), listed in its run.json when that is readable, and a
/// readable run.json names this folder (a copy of a run folder under another name is a user's
/// backup, not a run).
std::optional<std::string> run_folder_foreign_problem(const std::filesystem::path& folder);

/// Removes the run folders under out/runs that abcirl wrote and that `keep` does not list: the
/// runs of the batch that `--replace` replaced. Returns a warning for each other folder that
/// it leaves (not abcirl's, or holding someone else's file).
std::vector<std::string> remove_other_runs(const std::filesystem::path& out,
                                           const std::vector<std::string>& keep);

}  // namespace abcirl

// The report's output folder: which files abcirl-report may replace or remove there (its
// manifest), staged writing, and the locks on the results folders it reads (docs/formats.md,
// "The report folder").
#include <memory>
#include <set>
#include <sstream>

#include <abcirl/core/atomic_file.h>
#include <abcirl/core/error.h>
#include <abcirl/core/ownership.h>
#include <abcirl/core/path_name.h>
#include <abcirl/report/report.h>

namespace abcirl::report {
namespace fs = std::filesystem;

namespace {

// The first line of a manifest written before manifests held checksums: one path a line.
constexpr const char* kLegacyManifestHeader =
    "# Files abcirl-report wrote here; it removes only these when they become stale.";

// True for a path that abcirl-report writes: a manifest naming anything else proves nothing
// about it (an edited manifest must not get a user's notes.md removed).
bool is_report_path(const std::string& path) {
  if (path == kReportFile || path == kCostsFile || path == kAppendixFile) return true;
  const std::string prefix = std::string(kFiguresFolder) + "/";
  if (path.rfind(prefix, 0) != 0 || !path.ends_with(".svg")) return false;
  return !path_name_problem(path.substr(prefix.size()));
}

// What the manifest of `out` says abcirl-report wrote there. A manifest with checksums (core
// OwnershipRecord) vouches for files that still hold the bytes it wrote; one of the older form
// (paths only) vouches for the files it lists that this generator writes now, which may be
// replaced but, without checksums, are never removed.
struct PreviousReport {
  std::optional<OwnershipRecord> record;
  std::set<std::string> legacy;
};

PreviousReport previous_report(const fs::path& out) {
  PreviousReport previous;
  const fs::path manifest = out / kManifestFile;
  if (!fs::exists(fs::symlink_status(manifest))) return previous;
  try {
    previous.record = OwnershipRecord::read(manifest);
    return previous;
  } catch (const InputError& error) {
    const std::string text = read_file(manifest);
    std::istringstream in(text);
    std::string line;
    if (!std::getline(in, line) || line != kLegacyManifestHeader) throw UsageError(error.what());
    while (std::getline(in, line)) {
      if (is_report_path(line)) previous.legacy.insert(line);
    }
  }
  return previous;
}

// Why abcirl-report may not replace `name` in `out`, or nullopt.
std::optional<std::string> replace_problem(const fs::path& out, const PreviousReport& previous,
                                           const std::string& name) {
  const fs::path path = out / name;
  if (!fs::exists(fs::symlink_status(path))) return std::nullopt;
  if (previous.legacy.count(name) && fs::is_regular_file(fs::symlink_status(path))) {
    return std::nullopt;
  }
  // COSTS.md is abcirl-report's by name where its manifest exists (manifest_of leaves it out).
  if (name == kCostsFile && (previous.record || !previous.legacy.empty())) return std::nullopt;
  if (!previous.record) {
    return path.string() + ": exists and abcirl-report did not write it (it is not in " +
           (out / kManifestFile).string() + ", which is missing)";
  }
  if (const std::optional<std::string> problem =
          foreign_file_problem(out, &*previous.record, name)) {
    return *problem + " (" + (out / kManifestFile).string() + ")";
  }
  return std::nullopt;
}

OwnershipRecord manifest_of(const std::vector<std::pair<std::string, std::string>>& files) {
  OwnershipRecord record(
      "files abcirl-report wrote here, with their checksums; it replaces or removes only these");
  // Wall-clock costs differ between regenerations: the manifest, committed with the report,
  // must be the same bytes for the same tables, so it leaves COSTS.md out.
  for (const auto& [name, content] : files) {
    if (name != kCostsFile) record.add(name, content);
  }
  return record;
}

}  // namespace

void write_report_files(const fs::path& out,
                        const std::vector<std::pair<std::string, std::string>>& files,
                        std::vector<std::string>& warnings) {
  const PreviousReport previous = previous_report(out);
  // Nothing that another hand wrote, or edited since, is overwritten.
  for (const auto& [name, content] : files) {
    if (const std::optional<std::string> problem = replace_problem(out, previous, name)) {
      throw UsageError(*problem + ": nothing was written: move it, or choose another --out");
    }
  }
  // Every file is staged before any is replaced: a failure (a full disk) leaves the previous
  // report, costs, figures and manifest exactly as they were.
  std::vector<std::unique_ptr<AtomicFile>> staged;
  for (const auto& [name, content] : files) {
    staged.push_back(std::make_unique<AtomicFile>(out / name));
    staged.back()->stream() << content;
  }
  std::vector<AtomicFile*> all;
  for (const auto& file : staged) all.push_back(file.get());
  for (AtomicFile* file : all) file->stage();
  // Written ahead: while the files are renamed, the manifest vouches for the old and the new
  // bytes of each, so a report killed between two renames leaves every file accounted for.
  OwnershipRecord ahead = manifest_of(files);
  std::set<std::string> stale;
  if (previous.record) {
    for (const std::string& name : previous.record->paths()) {
      if (!is_report_path(name)) continue;
      if (const std::optional<std::string> problem =
              foreign_file_problem(out, &*previous.record, name)) {
        warnings.push_back("left " + *problem);
        continue;
      }
      if (fs::is_regular_file(out / name)) ahead.add(name, read_file(out / name));
      stale.insert(name);
    }
  }
  ahead.write(out / kManifestFile);
  for (AtomicFile* file : all) file->commit();
  manifest_of(files).write(out / kManifestFile);
  // Figures this version no longer draws would be stale links; only those it wrote, unchanged
  // since, go.
  for (const auto& [name, content] : files) stale.erase(name);
  for (const std::string& name : stale) {
    if (!fs::is_regular_file(out / name)) continue;
    fs::remove(out / name);
    warnings.push_back("removed stale " + (out / name).string());
  }
  for (const std::string& name : previous.legacy) {
    bool written = false;
    for (const auto& [path, content] : files) written = written || path == name;
    if (!written && fs::is_regular_file(out / name)) {
      warnings.push_back("left " + (out / name).string() +
                         ": an older manifest lists it without a checksum, so it may have been "
                         "changed since; remove it if it is stale");
    }
  }
}

OutputFolder::OutputFolder(fs::path out) : out_(std::move(out)) {
  if (fs::exists(out_) && !fs::is_directory(out_)) {
    throw UsageError(out_.string() + ": exists and is not a folder: expected a report folder");
  }
  created_ = !fs::exists(out_);
  fs::create_directories(out_);
  remove_stale_partials(out_);  // a killed report's work folder and staged files
}

OutputFolder::~OutputFolder() {
  std::error_code ignored;
  if (created_ && !kept_ && fs::is_empty(out_, ignored)) fs::remove(out_, ignored);
}

std::vector<std::unique_ptr<FolderLock>> lock_result_folders(const fs::path& root) {
  std::vector<std::unique_ptr<FolderLock>> locks;
  std::error_code missing;
  for (const fs::directory_entry& entry : fs::directory_iterator(root, missing)) {
    if (entry.is_directory() && fs::exists(entry.path() / "experiment.json")) {
      locks.push_back(std::make_unique<FolderLock>(entry.path(), FolderLock::Mode::kShared));
    }
  }
  return locks;
}

}  // namespace abcirl::report

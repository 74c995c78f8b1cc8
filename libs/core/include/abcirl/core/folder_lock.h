#pragma once

#include <filesystem>

namespace abcirl {

/// An advisory lock (flock(2)) on a folder, held while the object lives, so that two abcirl
/// processes do not write one results folder at once. Exclusive for a process that assembles
/// or merges tables; shared for the shards of one batch, which write disjoint run folders.
/// The folder itself is locked (opened read-only), so a results folder that needs no writing
/// needs no write access either. Locks on network file systems may be unreliable
/// (docs/scale-out.md).
class FolderLock {
 public:
  enum class Mode { kShared, kExclusive };
  /// Takes the lock without waiting. Throws UsageError naming the folder when another process
  /// holds a conflicting lock, std::filesystem::filesystem_error when the folder cannot be
  /// opened.
  FolderLock(const std::filesystem::path& folder, Mode mode);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int descriptor_ = -1;
};

}  // namespace abcirl

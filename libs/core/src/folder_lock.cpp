#include <cerrno>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <abcirl/core/error.h>
#include <abcirl/core/folder_lock.h>

namespace abcirl {

FolderLock::FolderLock(const std::filesystem::path& folder, Mode mode) {
  errno = 0;
  descriptor_ = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (descriptor_ < 0) throw_file_error("cannot open the folder to lock it", folder.string());
  const int operation = (mode == Mode::kExclusive ? LOCK_EX : LOCK_SH) | LOCK_NB;
  if (::flock(descriptor_, operation) != 0) {
    const int reason = errno;
    ::close(descriptor_);
    descriptor_ = -1;
    if (reason == EWOULDBLOCK) {
      throw UsageError(folder.string() +
                       ": another abcirl process is writing this results folder (it holds a "
                       "lock on it); nothing was written: wait for it to finish, or choose "
                       "another --out");
    }
    errno = reason;
    throw_file_error("cannot lock the folder", folder.string());
  }
}

FolderLock::~FolderLock() {
  if (descriptor_ >= 0) ::close(descriptor_);  // closing releases the lock
}

}  // namespace abcirl

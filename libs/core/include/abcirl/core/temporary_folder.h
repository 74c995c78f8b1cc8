#pragma once

#include <filesystem>
#include <string>

namespace abcirl {

/// A fresh empty folder under the system temporary folder, named "<prefix>-XXXXXX" by
/// mkdtemp (so two objects never share one, even across processes), removed with everything
/// in it when the object goes away. The report keeps gnuplot scripts and data in one so they
/// never land in reports/; tests write their files in one.
class TemporaryFolder {
 public:
  /// Throws std::runtime_error when the folder cannot be created.
  explicit TemporaryFolder(const std::string& prefix);
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace abcirl

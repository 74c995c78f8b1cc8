#include <abcirl/core/atomic_file.h>

#include <abcirl/core/error.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace abcirl {
namespace {

constexpr std::string_view kPartialMarker = ".partial-";

std::filesystem::path temporary_path(const std::filesystem::path& path) {
  return path.string() + std::string(kPartialMarker) + std::to_string(::getpid());
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temporary_path(path_), ignored);
  }
}

void AtomicFile::commit() {
  if (committed_) throw std::logic_error("AtomicFile::commit called twice for " + path_.string());
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  const std::filesystem::path temporary = temporary_path(path_);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(temporary.string() + ": cannot open for writing");
    const std::string text = buffer_.str();
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(temporary);
      throw std::runtime_error(temporary.string() + ": write failed (disk full?)");
    }
  }
  std::filesystem::rename(temporary, path_);
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  AtomicFile file(path);
  file.stream() << content;
  file.commit();
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open file for reading");
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

bool is_partial_file(const std::filesystem::path& path) {
  return path.filename().string().find(kPartialMarker) != std::string::npos;
}

}  // namespace abcirl

#pragma once

// zstd-compressed text files (docs/formats.md, "Compressed tables"): a table whose name ends in
// ".zst" holds one zstd frame of its CSV text. Readers name the plain file ("epsilon.csv") and
// read whichever of it and its ".zst" form is stored.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

#include <abcirl/core/atomic_file.h>

namespace abcirl {

/// The suffix of a compressed file.
inline constexpr std::string_view kCompressedSuffix = ".zst";

/// The zstd level of every compressed file: fixed, and single-threaded, so that the bytes
/// depend only on the text (same seed and config give the same bytes whatever the thread
/// count). Level 1 is the cheapest; higher levels cost more CPU than the study's per-step
/// tables save (docs/performance.md).
inline constexpr int kZstdLevel = 1;

/// True when `path`'s name ends in ".zst".
bool is_compressed(const std::filesystem::path& path);

/// `path` with ".zst" appended.
std::filesystem::path compressed_path(const std::filesystem::path& path);

/// The file stored for `path`: `path` itself when it exists or names a compressed file,
/// otherwise its ".zst" form when that exists, otherwise `path` (so that a reader's error
/// names the file it expected).
std::filesystem::path stored_file(const std::filesystem::path& path);

/// The text of one or more zstd frames `bytes`, of at most `max_bytes` bytes. Throws
/// InputError naming `source` when the data are corrupt, cut short or larger.
std::string decompress(std::string_view bytes, const std::string& source,
                       std::uintmax_t max_bytes = kMaxInputBytes);

/// The text of stored_file(path): decompressed when it is compressed. Throws InputError
/// naming the stored file as read_file() and decompress() do.
std::string read_text(const std::filesystem::path& path, std::uintmax_t max_bytes = kMaxInputBytes);

/// A stream buffer that compresses what is written to it into `sink` as one zstd frame, with
/// buffers of a fixed size (ZSTD_CStreamInSize/OutSize), so that memory does not grow with the
/// text. finish() ends the frame; the destructor does not (an unfinished frame is a file cut
/// short, which readers refuse).
class ZstdOutputBuffer : public std::streambuf {
 public:
  explicit ZstdOutputBuffer(std::ostream& sink);
  ZstdOutputBuffer(const ZstdOutputBuffer&) = delete;
  ZstdOutputBuffer& operator=(const ZstdOutputBuffer&) = delete;
  ~ZstdOutputBuffer() override;

  /// Compresses what is buffered, ends the frame and writes it to the sink. Throws
  /// std::runtime_error when zstd fails; the sink's own state tells a write failure.
  void finish();

 protected:
  int_type overflow(int_type c) override;
  std::streamsize xsputn(const char* data, std::streamsize count) override;

 private:
  // Feeds the buffered input to zstd with `directive` until it has taken all of it (and, for
  // ZSTD_e_end, ended the frame).
  void compress(int directive);

  struct Context;
  std::unique_ptr<Context> context_;
  std::ostream& sink_;
  std::vector<char> input_;
  std::vector<char> output_;
  bool finished_ = false;
};

/// An std::ostream whose text reaches `sink` zstd-compressed (ZstdOutputBuffer).
class ZstdOutputStream : public std::ostream {
 public:
  explicit ZstdOutputStream(std::ostream& sink);
  void finish() { buffer_.finish(); }

 private:
  ZstdOutputBuffer buffer_;
};

/// Writes `text` to `path` through an AtomicFile, compressed when `path` ends in ".zst".
void write_text_atomically(const std::filesystem::path& path, std::string_view text);

/// The bytes `text` is stored as in a file named `path`: zstd-compressed when `path` ends in
/// ".zst", else `text` itself.
std::string stored_bytes(const std::filesystem::path& path, std::string_view text);

}  // namespace abcirl

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <zstd.h>

#include <abcirl/core/compressed_file.h>
#include <abcirl/core/error.h>

namespace abcirl {
namespace fs = std::filesystem;

namespace {

std::string zstd_reason(std::size_t code) { return ZSTD_getErrorName(code); }

}  // namespace

bool is_compressed(const fs::path& path) {
  const std::string name = path.filename().string();
  return name.size() > kCompressedSuffix.size() &&
         name.compare(name.size() - kCompressedSuffix.size(), kCompressedSuffix.size(),
                      kCompressedSuffix) == 0;
}

fs::path compressed_path(const fs::path& path) {
  return fs::path(path.string() + std::string(kCompressedSuffix));
}

fs::path stored_file(const fs::path& path) {
  if (is_compressed(path) || fs::exists(path)) return path;
  const fs::path compressed = compressed_path(path);
  return fs::exists(compressed) ? compressed : path;
}

std::string decompress(std::string_view bytes, const std::string& source,
                       std::uintmax_t max_bytes) {
  const std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> context(ZSTD_createDCtx(),
                                                                     &ZSTD_freeDCtx);
  if (!context) throw std::runtime_error(source + ": cannot allocate a zstd decompressor");
  const std::string expected = ": expected the zstd-compressed table abcirl writes";
  std::string text;
  std::vector<char> chunk(ZSTD_DStreamOutSize());
  ZSTD_inBuffer input{bytes.data(), bytes.size(), 0};
  // Nonzero until a frame has been read to its end.
  std::size_t pending = 1;
  // Until the input is used up and zstd has nothing more to give (an output chunk it did not
  // fill).
  for (;;) {
    ZSTD_outBuffer output{chunk.data(), chunk.size(), 0};
    pending = ZSTD_decompressStream(context.get(), &output, &input);
    if (ZSTD_isError(pending)) {
      throw InputError(source + ": corrupt zstd data (" + zstd_reason(pending) + ")" + expected);
    }
    text.append(chunk.data(), output.pos);
    if (text.size() > max_bytes) {
      throw InputError(source + ": decompresses to more than " + std::to_string(max_bytes) +
                       " bytes" + expected);
    }
    if (input.pos == input.size && output.pos < output.size) break;
  }
  if (pending != 0) {
    throw InputError(source + ": zstd data cut short (" +
                     (bytes.empty() ? std::string("an empty file") : "no end of frame") + ")" +
                     expected);
  }
  return text;
}

std::string read_text(const fs::path& path, std::uintmax_t max_bytes) {
  const fs::path stored = stored_file(path);
  std::string bytes = read_file(stored, max_bytes);
  if (!is_compressed(stored)) return bytes;
  return decompress(bytes, stored.string(), max_bytes);
}

struct ZstdOutputBuffer::Context {
  std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)> stream{ZSTD_createCCtx(), &ZSTD_freeCCtx};
};

ZstdOutputBuffer::ZstdOutputBuffer(std::ostream& sink)
    : context_(std::make_unique<Context>()),
      sink_(sink),
      input_(ZSTD_CStreamInSize()),
      output_(ZSTD_CStreamOutSize()) {
  ZSTD_CCtx* stream = context_->stream.get();
  if (stream == nullptr) throw std::runtime_error("cannot allocate a zstd compressor");
  // One thread (no workers) and a fixed level: the frame is a function of the text alone.
  for (const auto& [parameter, value] :
       {std::pair{ZSTD_c_compressionLevel, kZstdLevel}, std::pair{ZSTD_c_nbWorkers, 0},
        std::pair{ZSTD_c_checksumFlag, 1}}) {
    const std::size_t code = ZSTD_CCtx_setParameter(stream, parameter, value);
    if (ZSTD_isError(code)) throw std::runtime_error("zstd: " + zstd_reason(code));
  }
  setp(input_.data(), input_.data() + input_.size());
}

ZstdOutputBuffer::~ZstdOutputBuffer() = default;

void ZstdOutputBuffer::compress(int directive) {
  ZSTD_inBuffer input{pbase(), static_cast<std::size_t>(pptr() - pbase()), 0};
  const auto mode = static_cast<ZSTD_EndDirective>(directive);
  for (;;) {
    ZSTD_outBuffer output{output_.data(), output_.size(), 0};
    const std::size_t remaining =
        ZSTD_compressStream2(context_->stream.get(), &output, &input, mode);
    if (ZSTD_isError(remaining)) throw std::runtime_error("zstd: " + zstd_reason(remaining));
    sink_.write(output_.data(), static_cast<std::streamsize>(output.pos));
    const bool done = mode == ZSTD_e_end ? remaining == 0 : input.pos == input.size;
    if (done) break;
  }
  setp(input_.data(), input_.data() + input_.size());
}

ZstdOutputBuffer::int_type ZstdOutputBuffer::overflow(int_type c) {
  if (finished_) return traits_type::eof();
  compress(ZSTD_e_continue);
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

std::streamsize ZstdOutputBuffer::xsputn(const char* data, std::streamsize count) {
  if (finished_) return 0;
  std::streamsize written = 0;
  while (written < count) {
    if (pptr() == epptr()) compress(ZSTD_e_continue);
    const std::streamsize room = std::min<std::streamsize>(epptr() - pptr(), count - written);
    std::copy(data + written, data + written + room, pptr());
    pbump(static_cast<int>(room));
    written += room;
  }
  return written;
}

void ZstdOutputBuffer::finish() {
  if (finished_) return;
  compress(ZSTD_e_end);
  finished_ = true;
}

ZstdOutputStream::ZstdOutputStream(std::ostream& sink) : std::ostream(nullptr), buffer_(sink) {
  rdbuf(&buffer_);
}

std::string stored_bytes(const fs::path& path, std::string_view text) {
  if (!is_compressed(path)) return std::string(text);
  std::ostringstream bytes;
  ZstdOutputStream out(bytes);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.finish();
  return bytes.str();
}

void write_text_atomically(const fs::path& path, std::string_view text) {
  AtomicFile file(path);
  if (is_compressed(path)) {
    ZstdOutputStream out(file.stream());
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.finish();
  } else {
    file.stream() << text;
  }
  file.commit();
}

}  // namespace abcirl

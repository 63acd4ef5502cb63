// Reading an input whole (input_file.hpp): the UTF-8 check, the chunked read with its limit, and
// the system's reasons in words.

#include "apogee/io/input_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <memory>
#include <system_error>

#include <fmt/format.h>

#include "apogee/core/error.hpp"

namespace apogee {

std::optional<std::size_t> invalid_utf8_offset(std::string_view text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char b = byte(i);
    // The sequence's length and the range of its second byte (RFC 3629, section 4).
    std::size_t n = 1;
    unsigned char lo = 0x80, hi = 0xBF;
    if (b < 0x80) {
      ++i;
      continue;
    }
    if (b >= 0xC2 && b <= 0xDF) {
      n = 2;
    } else if (b >= 0xE0 && b <= 0xEF) {
      n = 3;
      lo = b == 0xE0 ? 0xA0 : 0x80;
      hi = b == 0xED ? 0x9F : 0xBF;
    } else if (b >= 0xF0 && b <= 0xF4) {
      n = 4;
      lo = b == 0xF0 ? 0x90 : 0x80;
      hi = b == 0xF4 ? 0x8F : 0xBF;
    } else {
      return i;
    }
    if (i + n > text.size() || byte(i + 1) < lo || byte(i + 1) > hi)
      return i;
    for (std::size_t k = 2; k < n; ++k) {
      if ((byte(i + k) & 0xC0U) != 0x80U)
        return i;
    }
    i += n;
  }
  return std::nullopt;
}

namespace {

// The system's reason, as a message continues it: "input/output error".
std::string reason(int error) {
  std::string text = std::generic_category().message(error);
  if (!text.empty()) {
    text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  }
  return text;
}

[[noreturn]] void fail(const std::string& name, int error, const char* kind) {
  const std::string shown = quoted_text(name);
  switch (error) {
    case ENOENT:
      throw SpecError(shown, "", "", "no such file");
    case EISDIR:
      throw SpecError(shown, "", "", fmt::format("is a directory, not {}", kind));
    default:
      throw SpecError(shown, "", "", fmt::format("cannot be read: {}", reason(error)));
  }
}

// Reads `in` to its end in chunks, refusing more than `max_bytes` (never trusting a size: a
// FIFO has none, /dev/zero never ends).
std::string read_all(std::FILE* in, const std::string& name, const char* kind,
                     std::size_t max_bytes) {
  constexpr std::size_t kChunk = std::size_t{64} << 10;
  std::string text;
  for (;;) {
    const std::size_t size = text.size();
    const std::size_t want = std::min(kChunk, max_bytes + 1 - size);
    text.resize(size + want);
    errno = 0;
    const std::size_t got = std::fread(text.data() + size, 1, want, in);
    text.resize(size + got);
    if (text.size() > max_bytes) {
      throw SpecError(quoted_text(name), "", "",
                      fmt::format("larger than {} MiB ({} bytes), the limit for {}",
                                  max_bytes >> 20, max_bytes, kind));
    }
    if (got < want) {
      if (std::ferror(in) == 0) {
        return text;  // end of file
      }
      const int error = errno;
      if (error == EINTR) {
        std::clearerr(in);  // interrupted by a signal: read on
        continue;
      }
      fail(name, error == 0 ? EIO : error, kind);
    }
  }
}

}  // namespace

std::string read_input_file(const std::string& path, const char* kind, std::size_t max_bytes) {
  errno = 0;
  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  const std::unique_ptr<std::FILE, Close> in(std::fopen(path.c_str(), "rb"));
  if (!in) {
    fail(path, errno == 0 ? EIO : errno, kind);
  }
  return read_all(in.get(), path, kind, max_bytes);
}

std::string read_standard_input(const char* kind, std::size_t max_bytes) {
  return read_all(stdin, kStandardInputName, kind, max_bytes);
}

}  // namespace apogee

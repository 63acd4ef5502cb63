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

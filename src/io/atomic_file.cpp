#include "apogee/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"

namespace apogee {

OutputSink::OutputSink(const std::string& path) : path_(path == "-" ? "" : path) {
  if (path_.empty()) {
    return;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec)) {
    throw UsageError(fmt::format("{}: is a directory, cannot write output there", path_));
  }
  // A device or a pipe (/dev/null, a FIFO) is written directly: it cannot be replaced.
  if (std::filesystem::exists(path_, ec) && !std::filesystem::is_regular_file(path_, ec)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd_ < 0) {
      throw UsageError(fmt::format("{}: cannot open for writing: {}", path_, std::strerror(errno)));
    }
    direct_ = true;
    return;
  }
  const std::filesystem::path target(path_);
  const std::string folder = target.has_parent_path() ? target.parent_path().string() : ".";
  std::string pattern = fmt::format("{}/.{}.tmp-XXXXXX", folder, target.filename().string());
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  fd_ = ::mkstemp(buffer.data());
  if (fd_ < 0) {
    throw UsageError(
        fmt::format("{}: cannot create a file in {}: {}", path_, folder, std::strerror(errno)));
  }
  temp_path_ = buffer.data();
}

OutputSink::~OutputSink() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
  if (!committed_ && !temp_path_.empty()) {
    ::unlink(temp_path_.c_str());
  }
}

void OutputSink::flush_stdout() {
  if (std::fwrite(pending_.data(), 1, pending_.size(), stdout) != pending_.size()) {
    throw UsageError("cannot write to standard output");
  }
  pending_.clear();
}

void OutputSink::write(const std::string& text) {
  if (path_.empty()) {
    // Held back until commit() or until it grows past kStdoutBuffer: a run that fails early
    // prints nothing; a long stream starts flowing after the first megabyte.
    pending_ += text;
    if (pending_.size() > kStdoutBuffer) {
      flush_stdout();
    }
    return;
  }
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      throw UsageError(fmt::format("{}: write failed: {}", temp_path_, std::strerror(errno)));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void OutputSink::commit() {
  if (path_.empty()) {
    flush_stdout();
    std::fflush(stdout);
    committed_ = true;
    return;
  }
  if (direct_) {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) {
      throw UsageError(fmt::format("{}: cannot write: {}", path_, std::strerror(errno)));
    }
    committed_ = true;
    return;
  }
  // Default permissions as for a newly created file (mkstemp makes it 0600).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd_, 0666 & ~mask);
  if (::fsync(fd_) != 0 || ::close(fd_) != 0) {
    fd_ = -1;
    throw UsageError(fmt::format("{}: cannot write: {}", path_, std::strerror(errno)));
  }
  fd_ = -1;
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    throw UsageError(fmt::format("{}: cannot replace: {}", path_, std::strerror(errno)));
  }
  committed_ = true;
}

}  // namespace apogee

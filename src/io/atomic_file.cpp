// The atomic output (atomic_file.hpp): the temporary file, its removal on signals and errors,
// the symlinks followed, and the rename that commits it.

#include "apogee/io/atomic_file.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"

namespace apogee {
namespace {

// The temporary file being written, for the signal and terminate handlers: a fixed buffer and a
// flag (async-signal-safe, no allocation). One sink at a time is covered (the CLI has one).
constexpr std::size_t kMaxTempPath = 4096;
std::array<char, kMaxTempPath> g_temp_path{};
volatile std::sig_atomic_t g_temp_armed = 0;
constexpr std::array<int, 4> kCleanupSignals{SIGINT, SIGTERM, SIGHUP, SIGQUIT};
std::array<struct sigaction, kCleanupSignals.size()> g_previous{};

extern "C" void remove_temp_and_reraise(int signal_number) {
  remove_pending_output();
  // The default action ends the process once the handler returns (the signal is blocked until
  // then): the exit status is the usual 128 + N.
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

sigset_t cleanup_set() {
  sigset_t set;
  ::sigemptyset(&set);
  for (const int s : kCleanupSignals) {
    ::sigaddset(&set, s);
  }
  return set;
}

//! Holds the cleanup signals back in this thread for its lifetime: arming, disarming and the
//! rename of commit() happen as one step for a handler.
class SignalsHeld {
 public:
  SignalsHeld() noexcept {
    const sigset_t set = cleanup_set();
    ::pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalsHeld() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;
  SignalsHeld(SignalsHeld&&) = delete;
  SignalsHeld& operator=(SignalsHeld&&) = delete;

 private:
  sigset_t old_{};
};

//! Registers `temp` for removal on a signal; false if another sink holds the slot.
bool arm(const std::string& temp) {
  if (g_temp_armed != 0 || temp.size() >= kMaxTempPath) {
    return false;
  }
  std::memcpy(g_temp_path.data(), temp.c_str(), temp.size() + 1);
  g_temp_armed = 1;
  struct sigaction action {};
  action.sa_handler = remove_temp_and_reraise;
  action.sa_mask = cleanup_set();
  for (std::size_t i = 0; i < kCleanupSignals.size(); ++i) {
    ::sigaction(kCleanupSignals[i], nullptr, &g_previous[i]);
    if (g_previous[i].sa_handler != SIG_IGN) {  // a signal ignored by the caller stays ignored
      ::sigaction(kCleanupSignals[i], &action, nullptr);
    }
  }
  return true;
}

void disarm() noexcept {
  for (std::size_t i = 0; i < kCleanupSignals.size(); ++i) {
    ::sigaction(kCleanupSignals[i], &g_previous[i], nullptr);
  }
  g_temp_armed = 0;
}

//! `fd` moved above 0-2 if it landed there (a closed stdin, stdout or stderr): nothing printed
//! on "standard output" may end up in the file.
int above_stdio(int fd) {
  if (fd < 0 || fd > STDERR_FILENO) {
    return fd;
  }
  const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, STDERR_FILENO + 1);
  ::close(fd);
  return moved;
}

//! `path` with symlinks followed to the file they name (which may not exist yet).
std::filesystem::path follow_links(const std::string& path) {
  namespace fs = std::filesystem;
  constexpr int kMaxLinks = 40;  // as the kernel's ELOOP limit
  fs::path p(path);
  for (int links = 0;; ++links) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) {
      return p;
    }
    if (links == kMaxLinks) {
      throw UsageError(fmt::format("{}: too many levels of symbolic links", path));
    }
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) {
      throw UsageError(fmt::format("{}: cannot read the symbolic link: {}", path, ec.message()));
    }
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
}

std::string errno_text() {
  return std::strerror(errno);
}

}  // namespace

void remove_pending_output() noexcept {
  if (g_temp_armed != 0) {
    g_temp_armed = 0;
    ::unlink(g_temp_path.data());
  }
}

OutputSink::OutputSink(const std::string& path) : path_(path == "-" ? "" : path) {
  if (path_.empty()) {
    return;
  }
  const std::filesystem::path target = follow_links(path_);
  target_ = target.string();
  std::error_code ec;
  if (std::filesystem::is_directory(target, ec)) {
    throw UsageError(fmt::format("{}: is a directory, cannot write output there", path_));
  }
  // A device or a pipe (/dev/null, a FIFO) is written directly: it cannot be replaced.
  if (std::filesystem::exists(target, ec) && !std::filesystem::is_regular_file(target, ec)) {
    fd_ = above_stdio(::open(target_.c_str(), O_WRONLY | O_CLOEXEC));
    if (fd_ < 0) {
      throw UsageError(fmt::format("{}: cannot open for writing: {}", path_, errno_text()));
    }
    direct_ = true;
    return;
  }
  const std::string folder = target.has_parent_path() ? target.parent_path().string() : ".";
  std::string pattern = fmt::format("{}/.{}.tmp-XXXXXX", folder, target.filename().string());
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const SignalsHeld held;  // no signal between the creation of the file and its registration
  fd_ = above_stdio(::mkostemp(buffer.data(), O_CLOEXEC));
  if (fd_ < 0) {
    throw UsageError(
        fmt::format("{}: cannot create a file in {}: {}", path_, folder, errno_text()));
  }
  temp_path_ = buffer.data();
  std::error_code absolute_ec;
  armed_ = arm(std::filesystem::absolute(temp_path_, absolute_ec).string());
}

OutputSink::~OutputSink() noexcept {
  try {
    if (fd_ >= 0) {
      ::close(fd_);
    }
    if (!committed_ && !temp_path_.empty()) {
      const SignalsHeld held;
      ::unlink(temp_path_.c_str());
      if (armed_) {
        disarm();
      }
    }
  } catch (...) {  // a destructor runs during unwinding (out of memory too): nothing may escape
  }
}

void OutputSink::flush_stdout() {
  errno = 0;
  if (std::fwrite(pending_.data(), 1, pending_.size(), stdout) != pending_.size() ||
      std::ferror(stdout) != 0) {
    throw OutputError(fmt::format("cannot write standard output: {}", errno_text()));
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
      throw OutputError(fmt::format("{}: cannot write: {}", path_, errno_text()));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void OutputSink::commit() {
  if (path_.empty()) {
    flush_stdout();
    // Under 4 KiB the data are still in stdio's buffer: a full disk or a closed stdout shows
    // only here.
    errno = 0;
    if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
      throw OutputError(fmt::format("cannot write standard output: {}", errno_text()));
    }
    committed_ = true;
    return;
  }
  if (direct_) {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) {
      throw OutputError(fmt::format("{}: cannot write: {}", path_, errno_text()));
    }
    committed_ = true;
    return;
  }
  // A file that is replaced keeps its mode and (when allowed) its owner and group; a new file
  // gets the default permissions of a newly created file (mkstemp makes it 0600).
  struct stat old {};
  mode_t mode = 0;
  if (::stat(target_.c_str(), &old) == 0 && S_ISREG(old.st_mode)) {
    if ((old.st_uid != ::geteuid() || old.st_gid != ::getegid()) &&
        ::fchown(fd_, old.st_uid, old.st_gid) != 0 &&
        ::fchown(fd_, static_cast<uid_t>(-1), old.st_gid) != 0) {
      // Not allowed (giving a file away needs privileges): the new file is the writer's.
    }
    mode = old.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  (void)::fchmod(fd_, mode);
  if (::fsync(fd_) != 0 || ::close(fd_) != 0) {
    fd_ = -1;
    throw OutputError(fmt::format("{}: cannot write: {}", path_, errno_text()));
  }
  fd_ = -1;
  const SignalsHeld held;  // renamed and unregistered as one step for a signal handler
  if (std::rename(temp_path_.c_str(), target_.c_str()) != 0) {
    throw OutputError(fmt::format("{}: cannot replace: {}", path_, errno_text()));
  }
  committed_ = true;
  if (armed_) {
    disarm();
    armed_ = false;
  }
}

}  // namespace apogee

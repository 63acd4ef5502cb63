#pragma once
// Writing an output atomically: a file replaced only once the whole of it is written (or
// standard output, held back), never left partial on an error or a signal.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace apogee {

//! The output could not be written (a full disk, a closed standard output, an I/O error) after
//! the run had started: the CLI reports it as a failure (exit 3), naming the file.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! An output that is either stdout or a file written atomically: the data go to a temporary
//! file in the same folder, renamed over the target by commit(). If commit() is never called
//! (an error, an exception), the temporary file is removed and the target is left untouched;
//! so it is on SIGINT, SIGTERM, SIGHUP and SIGQUIT while the temporary file exists (the
//! handler removes it, then the signal takes its default action: exit status 128 + N).
//! A symlink is written through: its final target is replaced, in the target's folder. A file
//! that is replaced keeps its mode and, when allowed, its owner and group.
//! Standard output is held back up to kStdoutBuffer bytes, so a run that fails before then
//! prints no data at all.
class OutputSink {
 public:
  //! `path` empty or "-" means standard output. @throw UsageError if the temp file cannot be made.
  explicit OutputSink(const std::string& path);
  ~OutputSink() noexcept;
  OutputSink(const OutputSink&) = delete;
  OutputSink& operator=(const OutputSink&) = delete;
  OutputSink(OutputSink&&) = delete;
  OutputSink& operator=(OutputSink&&) = delete;

  //! @throw OutputError when the data cannot be written.
  void write(const std::string& text);
  //! Flushes and renames the temporary file onto the target. @throw OutputError on I/O failure.
  void commit();
  bool is_stdout() const { return path_.empty(); }

 private:
  static constexpr std::size_t kStdoutBuffer = 1 << 20;
  void flush_stdout();
  std::string path_, temp_path_, pending_;
  std::string target_;  // path_ with its symlinks followed: the file that is replaced
  int fd_ = -1;
  bool committed_ = false;
  bool direct_ = false;  // a device or pipe, written in place
  bool armed_ = false;   // temp_path_ is removed by the signal handlers
};

//! Removes the temporary file of the OutputSink being written, if any. Async-signal-safe: for a
//! terminate or signal handler (the process is about to end without unwinding).
void remove_pending_output() noexcept;

}  // namespace apogee

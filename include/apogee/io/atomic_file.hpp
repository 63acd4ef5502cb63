#pragma once
#include <cstddef>
#include <string>

namespace apogee {

//! An output that is either stdout or a file written atomically: the data go to a temporary
//! file in the same folder, renamed over the target by commit(). If commit() is never called
//! (an error, an exception), the temporary file is removed and the target is left untouched.
//! Standard output is held back up to kStdoutBuffer bytes, so a run that fails before then
//! prints no data at all.
class OutputSink {
 public:
  //! `path` empty or "-" means standard output. @throw UsageError if the temp file cannot be made.
  explicit OutputSink(const std::string& path);
  ~OutputSink();
  OutputSink(const OutputSink&) = delete;
  OutputSink& operator=(const OutputSink&) = delete;
  OutputSink(OutputSink&&) = delete;
  OutputSink& operator=(OutputSink&&) = delete;

  void write(const std::string& text);
  //! Flushes and renames the temporary file onto the target. @throw UsageError on I/O failure.
  void commit();
  bool is_stdout() const { return path_.empty(); }

 private:
  static constexpr std::size_t kStdoutBuffer = 1 << 20;
  void flush_stdout();
  std::string path_, temp_path_, pending_;
  int fd_ = -1;
  bool committed_ = false;
  bool direct_ = false;  // a device or pipe, written in place
};

}  // namespace apogee

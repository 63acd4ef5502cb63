// OutputSink (`-o FILE`): atomic replacement, symlinks written through, modes kept, write errors
// named, the temporary file removed on a signal (docs/dev/testing.md, "Hardening").
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "apogee/core/error.hpp"
#include "apogee/io/atomic_file.hpp"

namespace apogee {
namespace {

namespace fs = std::filesystem;

static_assert(std::is_nothrow_destructible_v<OutputSink>,
              "the sink is destroyed during unwinding, out of memory too");

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "apogee-atomic-XXXXXX").string();
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    ASSERT_NE(::mkdtemp(buffer.data()), nullptr);
    dir_ = buffer.data();
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static void put(const std::string& file, const std::string& text) {
    std::ofstream(file, std::ios::binary) << text;
  }
  static std::string get(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  //! The temporary files of the writer left anywhere under the test folder.
  std::vector<std::string> temp_files() const {
    std::vector<std::string> left;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      if (e.path().filename().string().find(".tmp-") != std::string::npos) {
        left.push_back(e.path().string());
      }
    }
    return left;
  }
  static void write_file(const std::string& file, const std::string& text) {
    OutputSink out(file);
    out.write(text);
    out.commit();
  }
  static unsigned mode_of(const std::string& file) {
    struct stat st {};
    EXPECT_EQ(::stat(file.c_str(), &st), 0);
    return st.st_mode & 07777;
  }
  fs::path dir_;
};

TEST_F(AtomicFile, ReplacesTheFileAndLeavesNoTemporaryFile) {
  put(path("out.json"), "old");
  write_file(path("out.json"), "new");
  EXPECT_EQ(get(path("out.json")), "new");
  EXPECT_TRUE(temp_files().empty());
}

TEST_F(AtomicFile, UncommittedLeavesTheFileAndNoTemporaryFile) {
  put(path("out.json"), "old");
  {
    OutputSink out(path("out.json"));
    out.write("half");
  }
  EXPECT_EQ(get(path("out.json")), "old");
  EXPECT_TRUE(temp_files().empty());
}

TEST_F(AtomicFile, WritesThroughASymlinkInTheTargetsFolder) {
  fs::create_directory(dir_ / "data");
  put(path("data/real.json"), "old");
  fs::create_symlink(dir_ / "data/real.json", dir_ / "link.json");
  write_file(path("link.json"), "new");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.json")) << "the link was replaced by a file";
  EXPECT_EQ(get(path("data/real.json")), "new");
  EXPECT_TRUE(temp_files().empty());
}

TEST_F(AtomicFile, RelativeSymlinksAreFollowedFromTheirFolder) {
  fs::create_directory(dir_ / "a");
  put(path("a/real.json"), "old");
  fs::create_symlink("real.json", dir_ / "a/link1.json");   // a/link1.json -> a/real.json
  fs::create_symlink("a/link1.json", dir_ / "link2.json");  // link2.json -> a/link1.json
  write_file(path("link2.json"), "new");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link2.json"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "a/link1.json"));
  EXPECT_EQ(get(path("a/real.json")), "new");
}

TEST_F(AtomicFile, DanglingSymlinkCreatesItsTarget) {
  fs::create_symlink("new.json", dir_ / "link.json");
  write_file(path("link.json"), "data");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.json"));
  EXPECT_EQ(get(path("new.json")), "data");
}

TEST_F(AtomicFile, SymlinkLoopIsRefusedByName) {
  fs::create_symlink("loop2", dir_ / "loop1");
  fs::create_symlink("loop1", dir_ / "loop2");
  try {
    OutputSink out(path("loop1"));
    FAIL() << "a symlink loop was accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("loop1: too many levels of symbolic links"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(temp_files().empty());
}

TEST_F(AtomicFile, ReplacedFileKeepsItsMode) {
  for (const unsigned mode : {0600U, 0640U, 0755U}) {
    put(path("out.json"), "old");
    fs::permissions(path("out.json"), static_cast<fs::perms>(mode));
    write_file(path("out.json"), "new");
    EXPECT_EQ(mode_of(path("out.json")), mode) << std::oct << mode;
  }
}

TEST_F(AtomicFile, SymlinkTargetKeepsItsMode) {
  put(path("real.json"), "old");
  fs::permissions(path("real.json"), static_cast<fs::perms>(0600));
  fs::create_symlink("real.json", dir_ / "link.json");
  write_file(path("link.json"), "new");
  EXPECT_EQ(mode_of(path("real.json")), 0600U);
}

TEST_F(AtomicFile, NewFileGetsTheUmaskPermissions) {
  const mode_t old = ::umask(027);
  write_file(path("new.json"), "data");
  ::umask(old);
  EXPECT_EQ(mode_of(path("new.json")), 0640U);
}

TEST_F(AtomicFile, WriteErrorOnADeviceNamesIt) {
  if (!fs::exists("/dev/full")) {
    GTEST_SKIP() << "no /dev/full";
  }
  try {
    OutputSink out("/dev/full");
    out.write("data");
    out.commit();
    FAIL() << "writing /dev/full succeeded";
  } catch (const OutputError& e) {
    EXPECT_STREQ(e.what(), "/dev/full: cannot write: No space left on device");
  }
}

TEST_F(AtomicFile, PendingTemporaryFileIsRemovedForAHandler) {
  OutputSink out(path("out.json"));
  out.write("data");
  ASSERT_EQ(temp_files().size(), 1U);
  remove_pending_output();  // what the signal and terminate handlers do
  EXPECT_TRUE(temp_files().empty());
}

TEST_F(AtomicFile, SignalRemovesTheTemporaryFileAndKillsWithTheSignal) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    EXPECT_EXIT(
        {
          OutputSink out(path("out.json"));
          out.write("data");
          std::raise(sig);
          std::_Exit(0);  // not reached: the signal ends the process
        },
        ::testing::KilledBySignal(sig), "");
    EXPECT_TRUE(temp_files().empty()) << "signal " << sig;
    EXPECT_FALSE(fs::exists(path("out.json")));
  }
}

TEST_F(AtomicFile, SignalsAreLeftAsTheyWereAfterCommit) {
  struct sigaction before {};
  struct sigaction after {};
  ::sigaction(SIGINT, nullptr, &before);
  write_file(path("out.json"), "data");
  ::sigaction(SIGINT, nullptr, &after);
  EXPECT_EQ(after.sa_handler, before.sa_handler);
}

}  // namespace
}  // namespace apogee

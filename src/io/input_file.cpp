#include "apogee/io/input_file.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "apogee/core/error.hpp"

namespace apogee {

std::string read_input_file(const std::string& path, const char* kind) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw SpecError(path, "", "", fmt::format("is a directory, not {}", kind));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw SpecError(path, "", "", fs::exists(path, ec) ? "cannot be read" : "no such file");
  }
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    throw SpecError(path, "", "", "cannot be read");
  }
  return text;
}

}  // namespace apogee

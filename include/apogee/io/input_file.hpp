#pragma once
#include <string>

namespace apogee {

//! The whole content of the input file `path`, read as bytes. `kind` names what it should be
//! in messages ("a spec file"). @throw SpecError naming the file: a directory, no such file,
//! unreadable.
std::string read_input_file(const std::string& path, const char* kind);

}  // namespace apogee

#pragma once
// Reading an input file or standard input whole, with a size limit, a UTF-8 check and messages
// that name the file and the system's reason.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "apogee/core/error.hpp"  // quoted_text

namespace apogee {

//! Largest spec file read, in bytes (16 MiB; a spec is a few hundred bytes, long lists included).
inline constexpr std::size_t kMaxSpecFileBytes = std::size_t{16} << 20;
//! Largest apogee output `compare` reads, in bytes (64 MiB; about 50000 optimize cases in JSON).
inline constexpr std::size_t kMaxOutputFileBytes = std::size_t{64} << 20;
//! How standard input is named in messages and in the output's meta.spec (a SPEC of "-").
inline constexpr const char* kStandardInputName = "(standard input)";

//! The byte offset in `text` of the first byte that is not well-formed UTF-8 (RFC 3629: no
//! overlong forms, no surrogates, nothing above U+10FFFF), or nothing when all of it is.
std::optional<std::size_t> invalid_utf8_offset(std::string_view text);

//! The whole content of the input file `path`, read as bytes in chunks (FIFOs, process
//! substitution and /dev/stdin work), at most `max_bytes`. `kind` names what it should be in
//! messages ("a spec file"). @throw SpecError naming the file (cut by quoted_text): a directory,
//! no such file, larger than `max_bytes`, or the system's reason it cannot be read ("cannot be
//! read: input/output error", "...: too many levels of symbolic links", "...: file name too
//! long", "...: permission denied").
std::string read_input_file(const std::string& path, const char* kind, std::size_t max_bytes);

//! The whole of standard input, as read_input_file reads a file; messages name it
//! kStandardInputName.
std::string read_standard_input(const char* kind, std::size_t max_bytes);

}  // namespace apogee

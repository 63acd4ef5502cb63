#pragma once
// Drag curves from files (docs/reference/models.md): a CSV of Mach number and drag
// coefficient, read into the rows of a Cd(Mach) table and checked by the inline table's rules
// (mach_table_problem). Every rule broken is a SpecError naming the file and the line
// ("FILE:LINE: rule", exit 2), as for motor files.
//
// Three forms:
//   - RocketPy's: two columns "mach,cd", no header;
//   - the same under a header row naming the columns "mach" and "cd";
//   - named columns, of which "Mach number" and "Drag coefficient" are taken (OpenRocket's
//     export; its header row is a '#' line: the last comment before the first row that names a
//     Mach column).
// Names are compared without case, surrounding blanks and a unit in parentheses ("Mach number
// (-)"). Lines starting with '#' are comments, blank lines are skipped, fields are RFC 4180
// (io/csv.hpp) with their surrounding blanks trimmed, LF or CRLF; a UTF-8 byte-order mark at the
// start is skipped.

#include <cstddef>
#include <string>
#include <vector>

namespace apogee {

//! Largest Cd(Mach) file read, in bytes (16 MiB: an exported flight with many columns).
inline constexpr std::size_t kMaxDragFileBytes = std::size_t{16} << 20;

//! The rows of a Cd(Mach) file, valid as a Cd table (mach_table_problem finds nothing).
struct DragFile {
  std::vector<double> mach, cd;
};

//! Reads the Cd(Mach) file `text`; `shown` names it in messages ("shown:LINE: rule").
//! @throw SpecError on a broken rule.
DragFile parse_drag_file(const std::string& text, const std::string& shown);

}  // namespace apogee

#pragma once
// CSV as apogee reads and writes it (RFC 4180): fields quoted when they hold a comma, a quote or
// a line break, records ended by LF or CRLF.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace apogee {

//! One CSV field quoted per RFC 4180 when it holds a comma, quote, CR or LF.
std::string csv_field(std::string_view text);
//! csv_field(text) appended to `out`.
void append_csv_field(std::string& out, std::string_view text);

//! One record of a CSV text.
struct CsvRow {
  std::size_t line;  //!< where the record starts (1-based)
  std::vector<std::string> fields;
};
//! The records of a CSV text (blank lines at its end are none). @throw SpecError naming
//! `source`, the line and the column of bad quoting.
std::vector<CsvRow> parse_csv(std::string_view text, const std::string& source);

}  // namespace apogee

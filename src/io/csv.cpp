// CSV as apogee reads and writes it (RFC 4180).

#include "apogee/io/csv.hpp"

#include <fmt/format.h>

#include "apogee/core/error.hpp"

namespace apogee {

std::string csv_field(std::string_view text) {
  std::string out;
  append_csv_field(out, text);
  return out;
}

void append_csv_field(std::string& out, std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
    out += text;
    return;
  }
  out += '"';
  for (char c : text) {
    out += c;
    if (c == '"')
      out += '"';
  }
  out += '"';
}

std::vector<CsvRow> parse_csv(std::string_view text, const std::string& source) {
  std::vector<CsvRow> rows;
  std::size_t i = 0, line = 1, line_start = 0;
  const std::size_t n = text.size();
  auto fail = [&](std::size_t at_line, std::size_t column, const std::string& why) {
    throw SpecError(source, "", "",
                    fmt::format("malformed CSV at line {}, column {}: {}", at_line, column, why));
  };
  auto at_record_end = [&](std::size_t k) {
    return k >= n || text[k] == '\n' || (text[k] == '\r' && k + 1 < n && text[k + 1] == '\n');
  };
  while (i < n) {
    CsvRow row{line, {}};
    while (true) {  // one field per pass
      std::string field;
      if (i < n && text[i] == '"') {
        const std::size_t open_line = line, open_column = i - line_start + 1;
        ++i;
        while (true) {
          if (i >= n) {
            fail(open_line, open_column, "quoted field not closed before the end of the file");
          }
          const char c = text[i];
          if (c == '"') {
            if (i + 1 < n && text[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (c == '\n') {
            ++line;
            line_start = i + 1;
          }
          field += c;
          ++i;
        }
        if (!(at_record_end(i) || text[i] == ',')) {
          fail(line, i - line_start + 1,
               "a closing quote must be followed by a comma or the end of the line");
        }
      } else {
        while (!(at_record_end(i) || text[i] == ',')) {
          if (text[i] == '"') {
            fail(line, i - line_start + 1,
                 "a quote in an unquoted field (RFC 4180: quote the field and double the quote)");
          }
          field += text[i];
          ++i;
        }
      }
      row.fields.push_back(std::move(field));
      if (i < n && text[i] == ',') {
        ++i;
        continue;
      }
      break;
    }
    // End of record: CRLF, LF or the end of the file.
    if (i < n && text[i] == '\r') {
      ++i;
    }
    if (i < n && text[i] == '\n') {
      ++i;
      ++line;
      line_start = i;
    }
    rows.push_back(std::move(row));
  }
  // Blank lines at the end of the file are no records.
  while (!rows.empty() && rows.back().fields.size() == 1 && rows.back().fields[0].empty()) {
    rows.pop_back();
  }
  return rows;
}

}  // namespace apogee

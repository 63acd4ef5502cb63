// Drag curves from files (drag_file.hpp): the comment lines set aside, the records read by the
// CSV parser, the header found and its two columns picked, the rows read and checked as a Cd
// table by the inline table's rules.

#include "apogee/io/drag_file.hpp"

#include <algorithm>
#include <cctype>
#include <optional>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/numbers.hpp"
#include "apogee/io/csv.hpp"
#include "apogee/io/input_file.hpp"
#include "apogee/models/drag.hpp"

namespace apogee {
namespace {

// Blanks as std::isspace has them in the C locale.
constexpr const char* kBlanks = " \t\r\v\f";
// The UTF-8 byte-order mark that Excel and some editors write first: no content.
constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

std::string trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(kBlanks);
  if (first == std::string_view::npos)
    return {};
  return std::string(s.substr(first, s.find_last_not_of(kBlanks) - first + 1));
}

// The line's place as messages name it: "FILE:LINE".
std::string at_line(const std::string& shown, std::size_t line) {
  return fmt::format("{}:{}", shown, line);
}

// The text with its comment lines emptied (so the others keep their numbers), and the comments
// after their '#', by line.
struct Uncommented {
  std::string text;
  std::vector<std::pair<std::size_t, std::string>> comments;
};

Uncommented without_comments(std::string_view text) {
  Uncommented out;
  std::size_t number = 0, start = 0;
  while (start <= text.size()) {
    const auto end = std::min(text.find('\n', start), text.size());
    ++number;
    const std::string_view line = text.substr(start, end - start);
    const auto first = line.find_first_not_of(kBlanks);
    if (first != std::string_view::npos && line[first] == '#')
      out.comments.emplace_back(number, std::string(line.substr(first + 1)));
    else
      out.text += line;
    if (end < text.size())
      out.text += '\n';
    start = end + 1;
  }
  return out;
}

// A column's name as compared: lower case, without surrounding blanks and a unit in parentheses.
std::string column_name(std::string_view field) {
  std::string name = trimmed(field);
  if (const auto open = name.rfind('('); !name.empty() && name.back() == ')' && open != 0)
    name = trimmed(std::string_view(name).substr(0, open));
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return name;
}

bool names_mach(const std::string& name) {
  return name == "mach" || name == "mach number";
}
bool names_cd(const std::string& name) {
  return name == "cd" || name == "drag coefficient";
}

// Where the rows' two numbers are: the header's line (0: none) and field count, the columns.
struct Header {
  std::size_t line = 0;
  std::size_t fields = 2;
  std::size_t mach = 0, cd = 1;
};

std::string joined_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty())
      out += ',';
    out += trimmed(n);
  }
  return out;
}

// The header's Mach and Cd columns. @throw SpecError naming its line: one missing or twice.
Header columns_of(const std::vector<std::string>& names, std::size_t line,
                  const std::string& shown) {
  std::optional<std::size_t> mach, cd;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string name = column_name(names[i]);
    if (!names_mach(name) && !names_cd(name))
      continue;
    auto& column = names_mach(name) ? mach : cd;
    if (column) {
      throw SpecError(
          at_line(shown, line), "", "",
          fmt::format("two {} columns (fields {} and {})",
                      &column == &mach ? "Mach" : "drag coefficient", *column + 1, i + 1));
    }
    column = i;
  }
  if (!mach || !cd) {
    throw SpecError(
        at_line(shown, line), "", "",
        fmt::format("the header names no {} column: a Cd(Mach) file's columns are \"mach\" and "
                    "\"cd\", or \"Mach number\" and \"Drag coefficient\" (the header: \"{}\")",
                    !mach ? "Mach" : "drag coefficient", quoted_text(joined_names(names))));
  }
  return {line, names.size(), *mach, *cd};
}

std::vector<std::string> comma_fields(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = text.find(',', start);
    out.push_back(text.substr(start, comma - start));
    if (comma == std::string::npos)
      return out;
    start = comma + 1;
  }
}

// The header: the first record when its first field is no number; else the last comment before
// the first record that names a Mach column (OpenRocket's, event comments may follow it); else
// none (two columns).
Header header_of(const std::vector<CsvRow>& records, const Uncommented& u,
                 const std::string& shown) {
  const CsvRow& first = records.front();
  if (!parse_decimal(trimmed(first.fields.front())))
    return columns_of(first.fields, first.line, shown);
  // NOLINTNEXTLINE(modernize-loop-convert)
  for (auto it = u.comments.rbegin(); it != u.comments.rend(); ++it) {
    if (it->first > first.line)
      continue;
    const auto names = comma_fields(it->second);
    if (std::any_of(names.begin(), names.end(),
                    [](const std::string& n) { return names_mach(column_name(n)); }))
      return columns_of(names, it->first, shown);
  }
  return {};
}

double number_at(const CsvRow& row, std::size_t i, const std::string& shown, const char* what) {
  const std::string field = trimmed(row.fields[i]);
  if (const auto x = parse_decimal(field))
    return *x;
  throw SpecError(at_line(shown, row.line), "", "",
                  fmt::format("{} \"{}\" is not a finite number", what, quoted_text(field)));
}

// The records' rows: the header's two columns, read and checked as a Cd table.
DragFile rows_of(const std::vector<CsvRow>& records, const Header& h, const std::string& shown) {
  DragFile t;
  std::vector<std::size_t> lines;
  for (const CsvRow& row : records) {
    if (row.line == h.line)
      continue;
    if (row.fields.size() != h.fields) {
      throw SpecError(at_line(shown, row.line), "", "",
                      h.line != 0
                          ? fmt::format("expected {} fields, as the header (line {}) names, got {}",
                                        h.fields, h.line, row.fields.size())
                          : fmt::format("expected a row \"mach,cd\" (2 numbers), got {} field{}",
                                        row.fields.size(), row.fields.size() == 1 ? "" : "s"));
    }
    t.mach.push_back(number_at(row, h.mach, shown, "Mach"));
    t.cd.push_back(number_at(row, h.cd, shown, "Cd"));
    lines.push_back(row.line);
  }
  std::size_t bad = 0;
  if (auto problem = mach_table_problem(t.mach, t.cd, &bad)) {
    const bool row = t.mach.size() >= 2;
    throw SpecError(
        at_line(shown, row ? lines[bad] : std::max(h.line, records.front().line)), "", "",
        row ? fmt::format("{} (Mach {}, Cd {})", *problem, t.mach[bad], t.cd[bad]) : *problem);
  }
  return t;
}

}  // namespace

DragFile parse_drag_file(const std::string& file_text, const std::string& shown) {
  std::string_view text = file_text;
  if (text.substr(0, kByteOrderMark.size()) == kByteOrderMark)
    text.remove_prefix(kByteOrderMark.size());
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    throw SpecError(at_line(shown, static_cast<std::size_t>(line)), "", "",
                    fmt::format("a NUL byte at byte offset {}: a Cd(Mach) file is text",
                                nul + (file_text.size() - text.size())));
  }
  const Uncommented u = without_comments(text);
  std::vector<CsvRow> records = parse_csv(u.text, shown);
  std::erase_if(records, [](const CsvRow& r) {
    return r.fields.size() == 1 && trimmed(r.fields.front()).empty();
  });
  if (records.empty()) {
    throw SpecError(at_line(shown, 1), "", "",
                    "no rows: the file holds only comments or blank lines (a Cd(Mach) file has "
                    "rows \"mach,cd\")");
  }
  return rows_of(records, header_of(records, u, shown), shown);
}

}  // namespace apogee

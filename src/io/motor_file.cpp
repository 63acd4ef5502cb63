// Reading a motor file (motor_file.hpp, docs/reference/motors.md): RASP .eng or two-column CSV
// into a thrust curve, every broken rule named by file and line.

#include "apogee/io/motor_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/io/input_file.hpp"

namespace apogee {
namespace {

struct Line {
  std::size_t number;  // 1-based
  std::string text;    // without the line break and surrounding blanks
};

// Blanks as std::isspace has them in the C locale.
constexpr const char* kBlanks = " \t\r\v\f";

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(kBlanks);
  if (first == std::string::npos)
    return {};
  return s.substr(first, s.find_last_not_of(kBlanks) - first + 1);
}

// The non-blank lines of `text`, skipping comments that start with `comment`.
std::vector<Line> content_lines(const std::string& text, char comment) {
  std::vector<Line> lines;
  std::size_t number = 0, start = 0;
  while (start <= text.size()) {
    const auto end = std::min(text.find('\n', start), text.size());
    ++number;
    std::string t = trimmed(text.substr(start, end - start));
    if (!t.empty() && t.front() != comment)
      lines.push_back({number, std::move(t)});
    start = end + 1;
  }
  return lines;
}

std::vector<std::string> fields(const std::string& text, char separator) {
  std::vector<std::string> out;
  if (separator == ',') {
    std::size_t start = 0;
    for (;;) {
      const auto comma = text.find(',', start);
      out.push_back(trimmed(text.substr(start, comma - start)));
      if (comma == std::string::npos)
        return out;
      start = comma + 1;
    }
  }
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i])))
      ++i;
    const std::size_t j = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])))
      ++i;
    if (i > j)
      out.push_back(text.substr(j, i - j));
  }
  return out;
}

// The line's place as messages name it: "FILE:LINE".
std::string at_line(const std::string& shown, std::size_t line) {
  return fmt::format("{}:{}", shown, line);
}

std::optional<double> number(const std::string& field) {
  double x = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, x);
  if (ec != std::errc() || ptr != end || !std::isfinite(x))
    return std::nullopt;
  return x;
}

double number_at(const std::string& field, const std::string& where, const char* what) {
  if (auto x = number(field))
    return *x;
  throw SpecError(where, "", "",
                  fmt::format("{} \"{}\" is not a finite number", what, quoted_text(field)));
}

struct Rows {
  std::vector<double> t, thrust;
  std::vector<std::size_t> line;  // the file's line of each row
};

// "time thrust" rows from `lines` (the first `skip` lines are headers).
Rows read_rows(const std::vector<Line>& lines, std::size_t skip, char separator,
               const std::string& shown, const char* layout) {
  Rows rows;
  for (std::size_t i = skip; i < lines.size(); ++i) {
    const std::string where = at_line(shown, lines[i].number);
    const auto f = fields(lines[i].text, separator);
    if (f.size() != 2) {
      throw SpecError(where, "", "",
                      fmt::format("expected a row \"{}\" (2 numbers), got {} field{}{}", layout,
                                  f.size(), f.size() == 1 ? "" : "s",
                                  separator == ' ' && !f.empty() && !number(f.front())
                                      ? " (a second motor? give one motor per file)"
                                      : ""));
    }
    rows.t.push_back(number_at(f[0], where, "time"));
    rows.thrust.push_back(number_at(f[1], where, "thrust"));
    rows.line.push_back(lines[i].number);
  }
  return rows;
}

ThrustCurve curve_of(const Rows& rows, const std::string& shown, std::size_t header_line) {
  std::size_t bad = 0;
  if (auto problem = thrust_curve_problem(rows.t, rows.thrust, &bad)) {
    const bool row = rows.t.size() >= 2;
    throw SpecError(
        at_line(shown, row ? rows.line[bad] : header_line), "", "",
        row ? fmt::format("{} (time {} s, thrust {} N)", *problem, rows.t[bad], rows.thrust[bad])
            : *problem);
  }
  return {rows.t, rows.thrust};
}

// The motor's name, which the outputs print (JSON strings are UTF-8): refused where it is not
// UTF-8 text, with the byte and the valid text before it.
void check_name_is_utf8(const std::string& name, const std::string& where, const char* what) {
  if (const auto bad = invalid_utf8_offset(name)) {
    throw SpecError(
        where, "", "",
        fmt::format("{} is not UTF-8 text (byte 0x{:02X} after \"{}\"): save the file as UTF-8",
                    what, static_cast<unsigned char>(name[*bad]),
                    quoted_text(std::string_view(name).substr(0, *bad))));
  }
}

// The RASP header: name diameter_mm length_mm delays propellant_kg total_kg maker.
MotorFile read_eng(const std::vector<Line>& lines, const std::string& shown) {
  if (lines.empty()) {
    throw SpecError(shown, "", "", "no RASP header: the file holds only comments or blank lines");
  }
  const Line& head = lines.front();
  const std::string where = at_line(shown, head.number);
  const auto h = fields(head.text, ' ');
  if (h.size() != 7) {
    throw SpecError(where, "", "",
                    fmt::format("a RASP header has 7 fields (name diameter_mm length_mm delays "
                                "propellant_kg total_kg maker), got {}",
                                h.size()));
  }
  check_name_is_utf8(h[0], where, "the motor's name (the header's first field)");
  MotorFile m{h[0],
              h[6],
              curve_of(read_rows(lines, 1, ' ', shown, "time_s thrust_N"), shown, head.number),
              number_at(h[4], where, "propellant mass"),
              number_at(h[5], where, "total mass"),
              number_at(h[1], where, "diameter") / 1000.0,
              number_at(h[2], where, "length") / 1000.0};
  for (std::size_t k : {1, 2}) {
    if (!(number_at(h[k], where, k == 1 ? "diameter" : "length") > 0.0))
      throw SpecError(
          where, "", "",
          fmt::format("the {} must be > 0, got {}", k == 1 ? "diameter" : "length", h[k]));
  }
  if (!(*m.propellant_mass_kg > 0.0)) {
    throw SpecError(where, "", "", fmt::format("the propellant mass must be > 0 kg, got {}", h[4]));
  }
  if (!(*m.total_mass_kg > *m.propellant_mass_kg)) {
    throw SpecError(
        where, "", "",
        fmt::format("the total mass ({} kg) must exceed the propellant mass ({} kg)", h[5], h[4]));
  }
  return m;
}

MotorFile read_csv(const std::vector<Line>& lines, const std::string& shown,
                   const std::string& file_name) {
  if (lines.empty() ||
      fields(lines.front().text, ',') != std::vector<std::string>{"time_s", "thrust_N"}) {
    throw SpecError(at_line(shown, lines.empty() ? 1 : lines.front().number), "", "",
                    "a thrust curve CSV starts with the header \"time_s,thrust_N\"");
  }
  check_name_is_utf8(file_name, shown, "the file's name (a CSV motor's name)");
  // A CSV gives neither masses nor sizes.
  return {.name = file_name,
          .maker = "",
          .curve = curve_of(read_rows(lines, 1, ',', shown, "time_s,thrust_N"), shown,
                            lines.front().number),
          .propellant_mass_kg = std::nullopt,
          .total_mass_kg = std::nullopt,
          .diameter_m = std::nullopt,
          .length_m = std::nullopt};
}

// The UTF-8 byte-order mark that Excel and some editors write first: no content.
constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

}  // namespace

MotorFile parse_motor_file(const std::string& file_text, const std::string& format_name,
                           const std::string& shown) {
  const std::size_t skip =
      std::string_view(file_text).substr(0, kByteOrderMark.size()) == kByteOrderMark
          ? kByteOrderMark.size()
          : 0;
  const std::string text = file_text.substr(skip);
  // A NUL byte is no text (a binary file, a truncated download): named where it is, not taken
  // as the end of a field.
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const auto line = 1 + static_cast<std::size_t>(std::count(
                              text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n'));
    throw SpecError(at_line(shown, line), "", "",
                    fmt::format("a NUL byte at byte offset {}: a motor file is text", skip + nul));
  }
  if (format_name == "eng")
    return read_eng(content_lines(text, ';'), shown);
  const auto slash = shown.find_last_of('/');
  return read_csv(content_lines(text, '#'), shown,
                  slash == std::string::npos ? shown : shown.substr(slash + 1));
}

std::optional<std::string> motor_file_format(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return std::nullopt;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext != "eng" && ext != "csv")
    return std::nullopt;
  return ext;
}

}  // namespace apogee

#pragma once
// Numbers as apogee reads them from text (options, --set values, distributions, motor files):
// plain decimal notation only, the whole text, finite. No hexadecimal ("0x4"), no "inf" or
// "nan", no leading or trailing blanks, no digits followed by anything.

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

namespace apogee {

//! The finite double that `text` writes in decimal (fixed or scientific) notation, or nothing.
inline std::optional<double> parse_decimal(std::string_view text) {
  double x = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, x, std::chars_format::general);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(x))
    return std::nullopt;
  return x;
}

}  // namespace apogee

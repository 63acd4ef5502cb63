// The spec reader's pieces that know no schema: strict JSON parsing, the closest-name
// suggestion, and how messages point at, quote and list values.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/io/strict_json.hpp"
#include "spec_reader.hpp"

namespace apogee {

namespace spec_reader {

std::string escape_token(const std::string& key) {
  return json_pointer_token(key);
}

std::string pointer_of(const std::string& path) {
  std::string p = "/" + path;
  std::replace(p.begin(), p.end(), '.', '/');
  return p;
}

std::string show(const ordered_json& v) {
  if (v.is_number_float() && !std::isfinite(v.get<double>())) {
    return fmt::format("{}", v.get<double>());  // nlohmann would print null
  }
  std::string s = v.dump();
  if (s.size() > 60) {
    s = s.substr(0, 57) + "...";
  }
  return s;
}

std::string type_name(const ordered_json& v) {
  if (v.is_number())
    return "a number";
  if (v.is_string())
    return "a string";
  if (v.is_boolean())
    return "a boolean";
  if (v.is_null())
    return "null";
  if (v.is_array())
    return "a list";
  return "an object";
}

std::string joined(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names)
    list += (list.empty() ? "" : ", ") + n;
  return list;
}

}  // namespace spec_reader

using nlohmann::ordered_json;

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string closest_name(const std::string& name, const std::vector<std::string>& candidates) {
  auto lower = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
  };
  const std::string a = lower(name);
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& candidate : candidates) {
    const std::string b = lower(candidate);
    const std::size_t distance = edit_distance(a, b);
    // A prefix or suffix match (a unit suffix forgotten or wrong) also counts as close.
    const bool affix = b.size() > 3 && a.size() > 3 &&
                       (b.starts_with(a) || a.starts_with(b) || b.ends_with(a) || a.ends_with(b));
    const std::size_t d = affix ? std::min<std::size_t>(distance, 1) : distance;
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  return best_distance <= limit ? best : std::string();
}

ordered_json parse_json_strict(const std::string& text, const std::string& source) {
  // nlohmann's lexer ends the document at a NUL byte: whatever follows (garbage, a second spec)
  // would be ignored.
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    throw SpecError(source, "", "",
                    fmt::format("a NUL byte at byte offset {}: a spec is JSON text", nul));
  }
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw SpecError(source, "", "", "the spec is empty (expected a JSON object)");
  }
  // Duplicate keys are refused by parse_json_unique_keys (nlohmann keeps the last silently).
  const auto depth_limit = [&source](int depth, ordered_json::parse_event_t /*event*/,
                                     ordered_json& /*parsed*/) {
    if (depth > kMaxSpecDepth) {
      throw SpecError(source, "", "",
                      fmt::format("nesting deeper than {} levels is not a spec", kMaxSpecDepth));
    }
    return true;
  };
  try {
    return parse_json_unique_keys(text, depth_limit);
  } catch (const DuplicateJsonKey& e) {
    throw SpecError(source, e.pointer(), "", "duplicate key (each key may appear once in an object)");
  } catch (const ordered_json::parse_error& e) {
    std::string what = e.what();
    const auto at = what.find("parse error");
    if (at != std::string::npos) {
      what = what.substr(at);
    }
    throw SpecError(source, "", "", "invalid JSON: " + what);
  } catch (const ordered_json::out_of_range& e) {
    // nlohmann reports a literal beyond the range of a double (1e999) as out_of_range.406.
    std::string what = e.what();
    const auto at = what.find("number overflow");
    throw SpecError(source, "", "",
                    fmt::format("invalid JSON: {} (numbers must be finite doubles, |x| < 1.8e308)",
                                at == std::string::npos ? what : what.substr(at)));
  }
}

}  // namespace apogee

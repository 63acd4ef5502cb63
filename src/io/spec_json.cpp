// The spec reader's pieces that know no schema: strict JSON parsing, the closest-name
// suggestion, and how messages point at, quote and list values.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "spec_reader.hpp"

namespace apogee {

namespace spec_reader {

std::string escape_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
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
using spec_reader::escape_token;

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

// Tracks the path of keys while nlohmann parses, to reject duplicate keys (nlohmann keeps the
// last silently) and nesting deeper than kMaxSpecDepth.
class StrictParse {
 public:
  explicit StrictParse(const std::string& source) : source_(source) {}

  bool on_event(int depth, ordered_json::parse_event_t event, const ordered_json& parsed) {
    using E = ordered_json::parse_event_t;
    if (depth > kMaxSpecDepth) {
      throw SpecError(source_, "", "",
                      fmt::format("nesting deeper than {} levels is not a spec", kMaxSpecDepth));
    }
    switch (event) {
      case E::object_start:
      case E::array_start: {
        std::string name = element_name();
        stack_.push_back({event == E::array_start, -1, {}, std::move(name)});
        break;
      }
      case E::object_end:
      case E::array_end:
        stack_.pop_back();
        break;
      case E::key:
        on_key(parsed.get<std::string>());
        break;
      case E::value:
        if (!stack_.empty() && stack_.back().is_array) {
          ++stack_.back().index;
        }
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool is_array;
    long index;
    std::vector<std::string> keys;
    std::string name;  // this container's key or index in its parent
  };

  void on_key(std::string key) {
    pending_key_ = std::move(key);
    auto& keys = stack_.back().keys;
    if (std::find(keys.begin(), keys.end(), pending_key_) != keys.end()) {
      throw SpecError(source_, pointer(pending_key_), "",
                      "duplicate key (each key may appear once in an object)");
    }
    keys.push_back(pending_key_);
  }
  std::string pointer(const std::string& leaf) const {
    std::string p;
    for (std::size_t i = 1; i < stack_.size(); ++i) {
      p += fmt::format("/{}", escape_token(stack_[i].name));
    }
    return fmt::format("{}/{}", p, escape_token(leaf));
  }
  std::string element_name() {
    if (stack_.empty())
      return "";
    Frame& top = stack_.back();
    if (top.is_array) {
      return std::to_string(++top.index);
    }
    return pending_key_;
  }

  const std::string& source_;
  std::vector<Frame> stack_;
  std::string pending_key_;
};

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
  StrictParse strict(source);
  try {
    return ordered_json::parse(
        text, [&strict](int depth, ordered_json::parse_event_t event, ordered_json& parsed) {
          return strict.on_event(depth, event, parsed);
        });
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

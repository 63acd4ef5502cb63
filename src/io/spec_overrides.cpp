// --unset PATH and --set PATH=VALUE (docs/reference/spec.md): each parsed, its path checked
// against the schema, and applied to the document before it is validated.

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/numbers.hpp"
#include "apogee/io/input_file.hpp"
#include "spec_reader.hpp"

namespace apogee::spec_reader {
namespace {

ordered_json override_number(const std::string& s, const std::string& source,
                             const std::string& pointer) {
  if (const auto x = parse_decimal(s))
    return ordered_json(*x);
  // inf and nan are numbers the leaf's own rule refuses, with the list element's pointer.
  for (const char* special : {"inf", "-inf", "+inf", "nan", "-nan", "infinity", "-infinity"}) {
    if (s == special)
      return ordered_json(std::stod(s));
  }
  throw SpecError(source, pointer, fmt::format("\"{:.100}\"", s),
                  "expected a number in decimal notation");
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  std::string part;
  while (std::getline(in, part, sep)) {
    parts.push_back(part);
  }
  if (!s.empty() && s.back() == sep) {
    parts.emplace_back();
  }
  return parts;
}

// A --set value: "a:b:c" is a range, "a,b,c" a list, anything else JSON (or a bare string).
ordered_json override_value(const std::string& text, const std::string& source,
                            const std::string& pointer) {
  if (!text.empty() && (text.front() == '[' || text.front() == '{' || text.front() == '"')) {
    // The rules of a file's JSON: no duplicate keys, no NUL, finite numbers.
    try {
      return parse_json_strict(text, source);
    } catch (const SpecError& e) {
      throw SpecError(source, pointer + e.pointer(), text, e.rule());
    }
  }
  if (text.find(':') != std::string::npos) {
    const auto parts = split(text, ':');
    if (parts.size() != 3) {
      throw SpecError(source, pointer, fmt::format("\"{}\"", text),
                      "a range is written FROM:TO:STEP");
    }
    return ordered_json{{"from", override_number(parts[0], source, pointer)},
                        {"to", override_number(parts[1], source, pointer)},
                        {"step", override_number(parts[2], source, pointer)}};
  }
  if (text.find(',') != std::string::npos) {
    ordered_json list = ordered_json::array();
    for (const auto& p : split(text, ','))
      list.push_back(override_number(p, source, pointer));
    return list;
  }
  try {
    return ordered_json::parse(text);
  } catch (const ordered_json::parse_error&) {
    if (const auto bad = invalid_utf8_offset(text))  // the outputs' JSON is UTF-8
      throw SpecError(source, pointer, "",
                      fmt::format("a text value must be UTF-8 (byte 0x{:02X} at offset {})",
                                  static_cast<unsigned char>(text[*bad]), *bad));
    return ordered_json(text);
  } catch (const ordered_json::out_of_range&) {
    throw SpecError(source, pointer, fmt::format("\"{}\"", text), "must be a finite number");
  }
}

// A --set value of engine.thrust_curve: "a.eng,b.eng" a list of paths, each read as a value of
// its own (override_value: a path is a string); anything else as override_value reads it.
ordered_json override_paths(const std::string& text, const std::string& source,
                            const std::string& pointer) {
  if (text.empty() || text.front() == '[' || text.front() == '"' ||
      text.find(',') == std::string::npos)
    return override_value(text, source, pointer);
  ordered_json list = ordered_json::array();
  for (const auto& p : split(text, ','))
    list.push_back(override_value(p, source, fmt::format("{}/{}", pointer, list.size())));
  return list;
}

// One --set PATH=VALUE, split and its path checked against the schema (a leaf, or a top-level
// text key: --set description=TEXT).
struct Assignment {
  std::string where;  // "--set PATH=VALUE", the source its errors name
  std::string path, pointer, section, key, value;
};

// A path the schema does not know: the closest path it knows (its leaves and `more`).
[[noreturn]] void throw_unknown_path(const Assignment& a, const std::vector<std::string>& more) {
  if (auto retired = retired_key_rule(a.path))
    throw SpecError(a.where, a.pointer, "", *retired);
  std::vector<std::string> all = leaf_paths();
  if (a.section.empty())
    all.insert(all.end(), more.begin(), more.end());  // after the leaves: they win ties
  const std::string near = closest_name(a.path, all);
  throw SpecError(
      a.where, a.pointer, "",
      fmt::format("{}{}",
                  a.section.empty() || is_section(a.section) ? "unknown key" : "unknown section",
                  near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near)));
}

Assignment parse_assignment(const std::string& assignment) {
  Assignment a;
  a.where = fmt::format("--set {}", assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw SpecError(a.where, "", "",
                    "an override is written PATH=VALUE, e.g. vehicle.mass_ratio=6");
  }
  a.path = assignment.substr(0, eq);
  a.pointer = pointer_of(a.path);
  const auto dot = a.path.find('.');
  a.section = dot == std::string::npos ? "" : a.path.substr(0, dot);
  a.key = dot == std::string::npos ? a.path : a.path.substr(dot + 1);
  a.value = assignment.substr(eq + 1);
  if (!is_leaf(a.section, a.key) && !is_top_level_text(a.path)) {
    throw_unknown_path(a, {});
  }
  return a;
}

// --unset PATH: a leaf, a section or a top-level text key ("description").
Assignment parse_removal(const std::string& path) {
  Assignment a;
  a.where = quoted_text(fmt::format("--unset {}", path));
  a.path = path;
  a.pointer = pointer_of(path);
  const auto dot = path.find('.');
  a.section = dot == std::string::npos ? "" : path.substr(0, dot);
  a.key = dot == std::string::npos ? path : path.substr(dot + 1);
  const bool top_level = a.section.empty() && (is_section(a.key) || is_top_level_text(a.key));
  if (!top_level && !is_leaf(a.section, a.key)) {
    throw_unknown_path(a, top_level_names());
  }
  return a;
}

// Removes the key `a` names from `doc` (--unset PATH, --set PATH=null). @throw SpecError from
// a.where when the document does not hold it, suggesting the closest key it holds.
void remove_key(ordered_json& doc, const Assignment& a) {
  ordered_json* parent = &doc;
  if (!a.section.empty()) {
    const auto it = doc.find(a.section);
    parent = it != doc.end() && it->is_object() ? &*it : nullptr;
  }
  if (parent != nullptr && parent->erase(a.key) > 0) {
    return;
  }
  // The keys held where the key was looked for (the top level, or its section).
  std::vector<std::string> present;
  if (parent != nullptr) {
    for (const auto& [key, _] : parent->items())
      present.push_back(a.section.empty() ? key : fmt::format("{}.{}", a.section, key));
  }
  const std::string near = closest_name(a.path, present);
  const std::string hint = !near.empty() ? fmt::format("; did you mean \"{}\"?", near)
                           : present.empty()
                               ? ""
                               : quoted_text(fmt::format(" (it has {})", joined(present)));
  throw SpecError(a.where, a.pointer, "",
                  fmt::format("the spec has no such key, nothing to remove{}", hint));
}

}  // namespace

void apply_removals(ordered_json& doc, const std::vector<std::string>& removals) {
  for (const std::string& path : removals) {
    remove_key(doc, parse_removal(path));
  }
}

std::vector<std::pair<std::string, std::string>> apply_overrides(
    ordered_json& doc, const std::string& source, const std::vector<std::string>& overrides) {
  std::vector<std::pair<std::string, std::string>> set_sources;
  for (const std::string& assignment : overrides) {
    const Assignment a = parse_assignment(assignment);
    // A text key (description=...) takes the text as it is: "4,6" or "null" are its words;
    // engine.thrust_curve's "a.eng,b.eng" is a list of paths.
    ordered_json value = is_top_level_text(a.path) ? ordered_json(a.value)
                         : a.path == leaf(TextLeaf::kThrustCurve).path()
                             ? override_paths(a.value, a.where, a.pointer)
                             : override_value(a.value, a.where, a.pointer);
    if (value.is_null()) {  // PATH=null removes the key, as --unset PATH does
      remove_key(doc, a);
      continue;
    }
    if (a.section.empty()) {
      doc[a.key] = std::move(value);
    } else {
      if (doc.contains(a.section) && !doc[a.section].is_object()) {
        throw SpecError(source, "/" + a.section, show(doc[a.section]),
                        "a section must be an object");
      }
      doc[a.section][a.key] = std::move(value);
    }
    set_sources.emplace_back(a.pointer, a.where);
  }
  return set_sources;
}

}  // namespace apogee::spec_reader

// An apogee output read as records: which format it is (JSON, JSON Lines, CSV, told apart by
// content), and the JSON and JSON Lines readers, which flatten each case to its leaves (the CSV
// reader is output_records_csv.cpp).

#include "apogee/io/output_records.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apogee/core/error.hpp"
#include "apogee/io/input_file.hpp"
#include "apogee/io/json_writer.hpp"
#include "apogee/io/strict_json.hpp"
#include "output_records_build.hpp"

namespace apogee {

using nlohmann::ordered_json;
using records::Fields;
using records::kNotAnOutput;

const char* output_format_name(OutputFormat format) {
  switch (format) {
    case OutputFormat::kJson:
      return "JSON";
    case OutputFormat::kJsonl:
      return "JSON Lines";
    case OutputFormat::kCsv:
      return "CSV";
  }
  return "?";
}

namespace records {

void add_field(Fields& fields, std::unordered_map<std::string, int>& seen, std::string key,
               FieldValue value) {
  int& count = seen[key];
  ++count;
  if (count > 1) {
    key += fmt::format("#{}", count);
  }
  fields.emplace_back(std::move(key), std::move(value));
}

void add_record(OutputRecords& out, std::unordered_map<std::string, int>& seen, OutputRecord r) {
  int& count = seen[r.label];
  ++count;
  if (count > 1) {
    r.label += fmt::format("#{}", count);
  }
  out.records.push_back(std::move(r));
}

}  // namespace records

namespace {

using records::add_field;
using records::add_record;

//! Apogee outputs nest a few levels (the resolved spec at most 16 below meta); the readers
//! recurse once per level, so deeper input is refused before it can exhaust the stack.
constexpr int kMaxNesting = 64;

//! `text` parsed strictly (parse_json_unique_keys: a key once an object) and no deeper than
//! kMaxNesting; `first_line` is the line of the file `text` starts at. @throw SpecError naming
//! `source` (a duplicate key by its line, key and pointer); nlohmann's parse_error.
ordered_json parse_json(std::string_view text, const std::string& source,
                        std::size_t first_line = 1) {
  int depth = 0;
  const ordered_json::parser_callback_t limit =
      [&](int /*depth*/, ordered_json::parse_event_t event, ordered_json& /*parsed*/) {
        using E = ordered_json::parse_event_t;
        if (event == E::object_start || event == E::array_start) {
          if (++depth > kMaxNesting) {
            throw SpecError(source, "", "",
                            fmt::format("JSON nested deeper than {} levels: not an apogee output",
                                        kMaxNesting));
          }
        } else if (event == E::object_end || event == E::array_end) {
          --depth;
        }
        return true;
      };
  try {
    return parse_json_unique_keys(text, limit);
  } catch (const DuplicateJsonKey& e) {
    throw SpecError(source, "", "",
                    fmt::format("line {}: duplicate key {} (each key may appear once in an object)",
                                first_line + e.line() - 1, quoted_text(e.pointer())));
  } catch (const ordered_json::out_of_range& e) {  // a number beyond double (found by fuzzing)
    std::string what = e.what();
    const auto bracket = what.find("] ");
    throw SpecError(
        source, "", "",
        "malformed JSON: " + (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
}

// ---- JSON -----------------------------------------------------------------------------------

FieldValue json_leaf(const ordered_json& v) {
  using V = ordered_json::value_t;
  FieldValue f;
  switch (v.type()) {
    case V::string:
      f.kind = FieldValue::Kind::kString;
      f.text = v.get<std::string>();
      break;
    case V::boolean:
      f.kind = FieldValue::Kind::kBool;
      f.text = v.get<bool>() ? "true" : "false";
      break;
    case V::number_integer:
    case V::number_unsigned:
      f.kind = FieldValue::Kind::kNumber;
      f.number = v.get<double>();
      f.text = v.dump();
      break;
    case V::number_float:
      f.kind = FieldValue::Kind::kNumber;
      f.number = v.get<double>();
      f.text = std::isfinite(f.number) ? format_number(f.number) : v.dump();
      break;
    case V::array:
      f.kind = FieldValue::Kind::kEmptyArray;
      f.text = "[]";
      break;
    case V::object:
      f.kind = FieldValue::Kind::kEmptyObject;
      f.text = "{}";
      break;
    default:
      f.kind = FieldValue::Kind::kNull;
      f.text = "null";
      break;
  }
  return f;
}

void flatten(const ordered_json& v, const std::string& path, Fields& fields,
             std::unordered_map<std::string, int>& seen) {
  if (v.is_object() && !v.empty()) {
    for (const auto& [key, value] : v.items()) {
      std::string child = path;
      if (!child.empty()) {
        child += '.';
      }
      child += key;
      flatten(value, child, fields, seen);
    }
  } else if (v.is_array() && !v.empty()) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      flatten(v[i], fmt::format("{}[{}]", path, i), fields, seen);
    }
  } else {
    add_field(fields, seen, path, json_leaf(v));
  }
}

//! The arrays of records in a JSON document: "cases" (optimize, simulate, curve) and
//! "strategies" (dispersion, size).
bool is_record_array(const std::string& key) {
  return key == "cases" || key == "strategies";
}

//! The record of everything but the records in a JSON document (or the first JSON Lines line):
//! `meta.*` and any other top-level key under its own name.
OutputRecord meta_record(const ordered_json& doc) {
  OutputRecord r{OutputRecord::Kind::kMeta, "meta", {}};
  std::unordered_map<std::string, int> seen;
  for (const auto& [key, value] : doc.items()) {
    if (!is_record_array(key)) {
      flatten(value, key, r.fields, seen);
    }
  }
  return r;
}

//! The schema the meta object names, or "".
std::string schema_of(const ordered_json& doc) {
  const auto meta = doc.find("meta");
  if (meta == doc.end() || !meta->is_object())
    return "";
  const auto schema = meta->find("schema");
  return schema != meta->end() && schema->is_string() ? schema->get<std::string>() : "";
}

//! The record of a case (`label_key` "case") or of a strategy ("strategy"), labelled by that
//! field (else by its index) and holding the others.
OutputRecord case_record(const ordered_json& c, std::size_t index,
                         const std::string& label_key = "case") {
  OutputRecord r;
  r.kind = label_key == "case" ? OutputRecord::Kind::kCase : OutputRecord::Kind::kStrategy;
  const auto it = c.find(label_key);
  if (it == c.end()) {
    r.label = std::to_string(index);
  } else if (it->is_string()) {
    r.label = it->get<std::string>();
  } else {
    r.label = it->dump();
  }
  std::unordered_map<std::string, int> seen;
  for (const auto& [key, value] : c.items()) {
    if (key != label_key) {
      flatten(value, key, r.fields, seen);
    }
  }
  return r;
}

//! "line L, column C: what went wrong" for a nlohmann parse error in `text` (whose first line
//! is line `first_line` of the file).
std::string json_error(const ordered_json::parse_error& e, std::string_view text,
                       std::size_t first_line) {
  std::string what = e.what();
  const auto at = what.find("parse error");
  if (at != std::string::npos) {
    const auto colon = what.find(": ", at);
    what = colon == std::string::npos ? what.substr(at) : what.substr(colon + 2);
  }
  const std::size_t pos = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
  const std::string_view before = text.substr(0, pos);
  const std::size_t line =
      first_line + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  const auto last_newline = before.rfind('\n');
  const std::size_t column = last_newline == std::string_view::npos ? pos + 1 : pos - last_newline;
  return fmt::format("malformed JSON at line {}, column {}: {}", line, column, what);
}

OutputRecords from_json_document(const ordered_json& doc, const std::string& source) {
  OutputRecords out;
  out.format = OutputFormat::kJson;
  out.source = source;
  out.schema = schema_of(doc);
  if (doc.contains("meta")) {
    out.records.push_back(meta_record(doc));
  }
  for (const char* array : {"cases", "strategies"}) {
    const auto it = doc.find(array);
    if (it == doc.end())
      continue;
    const bool cases = std::string(array) == "cases";
    const char* what = cases ? "case" : "strategy";
    if (!it->is_array()) {
      throw SpecError(source, fmt::format("/{}", array), "",
                      fmt::format("not an array of {} objects", what));
    }
    std::unordered_map<std::string, int> seen{{"meta", 1}};
    for (std::size_t i = 0; i < it->size(); ++i) {
      if (!(*it)[i].is_object()) {
        throw SpecError(source, fmt::format("/{}/{}", array, i), "",
                        fmt::format("not a {} object", what));
      }
      add_record(out, seen, case_record((*it)[i], i, what));
    }
  }
  return out;
}

struct TextLine {
  std::size_t number;
  std::string_view text;
};

std::vector<TextLine> nonblank_lines(std::string_view text) {
  std::vector<TextLine> lines;
  std::size_t start = 0, number = 1;
  while (start <= text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) {
      end = text.size();
    }
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') {
      line.remove_suffix(1);
    }
    if (line.find_first_not_of(" \t\r") != std::string_view::npos) {
      lines.push_back({number, line});
    }
    if (end == text.size()) {
      break;
    }
    start = end + 1;
    ++number;
  }
  return lines;
}

OutputRecords from_json_lines(const std::vector<TextLine>& lines, const std::string& source) {
  OutputRecords out;
  out.format = OutputFormat::kJsonl;
  out.source = source;
  std::unordered_map<std::string, int> seen{{"meta", 1}};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ordered_json v;
    try {
      v = parse_json(lines[i].text, source, lines[i].number);
    } catch (const ordered_json::parse_error& e) {
      throw SpecError(source, "", "", json_error(e, lines[i].text, lines[i].number));
    }
    if (!v.is_object()) {
      throw SpecError(source, "", "",
                      fmt::format("JSON Lines: line {} is not a JSON object", lines[i].number));
    }
    if (i == 0) {
      if (!v.contains("meta")) {
        throw SpecError(
            source, "", "",
            "JSON Lines: the first line must hold {\"meta\": ...}; " + std::string(kNotAnOutput));
      }
      out.records.push_back(meta_record(v));
      out.schema = schema_of(v);
    } else if (v.contains("meta") && !v.contains("case")) {
      throw SpecError(
          source, "", "",
          fmt::format("JSON Lines: line {} is a second {{\"meta\": ...}} line", lines[i].number));
    } else {
      add_record(out, seen, case_record(v, i - 1));
    }
  }
  return out;
}

OutputRecords parse_json_family(std::string_view text, const std::string& source) {
  try {
    const ordered_json doc = parse_json(text, source);
    if (!doc.is_object() || !(doc.contains("meta") || doc.contains("cases"))) {
      throw SpecError(source, "", "", kNotAnOutput);
    }
    return from_json_document(doc, source);
  } catch (const ordered_json::parse_error& whole) {
    // Several JSON objects, one a line? The first line parses on its own.
    const std::vector<TextLine> lines = nonblank_lines(text);
    if (lines.size() > 1) {
      bool first_is_object = false;
      try {
        first_is_object = parse_json(lines.front().text, source, lines.front().number).is_object();
      } catch (const ordered_json::parse_error&) {
      }
      if (first_is_object) {
        return from_json_lines(lines, source);
      }
    }
    throw SpecError(source, "", "", json_error(whole, text, 1));
  }
}

}  // namespace

OutputRecords parse_output(std::string_view text, const std::string& source) {
  // nlohmann's lexer ends a document at a NUL byte: whatever follows would be ignored.
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    throw SpecError(source, "", "",
                    fmt::format("a NUL byte at byte offset {}: an apogee output is text", nul));
  }
  std::string_view body = text;
  if (body.substr(0, 3) == "\xEF\xBB\xBF") {
    body.remove_prefix(3);
  }
  const auto first = body.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) {
    throw SpecError(source, "", "", "empty file: " + std::string(kNotAnOutput));
  }
  if (body[first] == '{') {
    return parse_json_family(text, source);
  }
  if (body[first] == '[') {
    throw SpecError(source, "", "", kNotAnOutput);
  }
  return records::parse_csv_output(body, source);
}

OutputRecords read_output(const std::string& path) {
  return parse_output(read_input_file(path, "an apogee output file", kMaxOutputFileBytes), path);
}

}  // namespace apogee

#include "apogee/io/compare.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <unordered_map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apogee/core/error.hpp"
#include "apogee/io/csv.hpp"
#include "apogee/io/input_file.hpp"
#include "apogee/io/json_writer.hpp"
#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"

namespace apogee {

using nlohmann::ordered_json;
using Fields = std::vector<std::pair<std::string, FieldValue>>;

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

namespace {

constexpr const char* kNotAnOutput =
    "unrecognised format: not an apogee output (a JSON object with \"meta\" and \"cases\", "
    "JSON Lines starting with {\"meta\": ...}, or CSV with a header holding a \"case\" column)";

//! Apogee outputs nest a few levels (the resolved spec at most 16 below meta); the readers
//! recurse once per level, so deeper input is refused before it can exhaust the stack.
constexpr int kMaxNesting = 64;

//! ordered_json::parse refusing nesting deeper than kMaxNesting (SpecError naming `source`).
ordered_json parse_json(std::string_view text, const std::string& source) {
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
    return ordered_json::parse(text, limit);
  } catch (const ordered_json::out_of_range& e) {  // a number beyond double (found by fuzzing)
    std::string what = e.what();
    const auto bracket = what.find("] ");
    throw SpecError(
        source, "", "",
        "malformed JSON: " + (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
}

// ---- Records --------------------------------------------------------------------------------

//! Appends (key, value), renaming a key already present (dotted JSON keys can collide with
//! nested ones) so that no field is lost.
void add_field(Fields& fields, std::unordered_map<std::string, int>& seen, std::string key,
               FieldValue value) {
  int& count = seen[key];
  ++count;
  if (count > 1) {
    key += fmt::format("#{}", count);
  }
  fields.emplace_back(std::move(key), std::move(value));
}

//! Appends a record, giving a label already present a distinct suffix.
void add_record(OutputRecords& out, std::unordered_map<std::string, int>& seen, OutputRecord r) {
  int& count = seen[r.label];
  ++count;
  if (count > 1) {
    r.label += fmt::format("#{}", count);
  }
  out.records.push_back(std::move(r));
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

//! The record of everything but "cases" in a JSON document (or the first JSON Lines line):
//! `meta.*` and any other top-level key under its own name.
OutputRecord meta_record(const ordered_json& doc) {
  OutputRecord r{"meta", {}};
  std::unordered_map<std::string, int> seen;
  for (const auto& [key, value] : doc.items()) {
    if (key != "cases") {
      flatten(value, key, r.fields, seen);
    }
  }
  return r;
}

OutputRecord case_record(const ordered_json& c, std::size_t index) {
  OutputRecord r;
  const auto it = c.find("case");
  if (it == c.end()) {
    r.label = std::to_string(index);
  } else if (it->is_string()) {
    r.label = it->get<std::string>();
  } else {
    r.label = it->dump();
  }
  std::unordered_map<std::string, int> seen;
  for (const auto& [key, value] : c.items()) {
    if (key != "case") {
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
  if (doc.contains("meta")) {
    out.records.push_back(meta_record(doc));
  }
  std::unordered_map<std::string, int> seen{{"meta", 1}};
  if (const auto it = doc.find("cases"); it != doc.end()) {
    if (!it->is_array()) {
      throw SpecError(source, "/cases", "", "not an array of case objects");
    }
    for (std::size_t i = 0; i < it->size(); ++i) {
      if (!(*it)[i].is_object()) {
        throw SpecError(source, fmt::format("/cases/{}", i), "", "not a case object");
      }
      add_record(out, seen, case_record((*it)[i], i));
    }
  }
  return out;
}

struct Line {
  std::size_t number;
  std::string_view text;
};

std::vector<Line> nonblank_lines(std::string_view text) {
  std::vector<Line> lines;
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

OutputRecords from_json_lines(const std::vector<Line>& lines, const std::string& source) {
  OutputRecords out;
  out.format = OutputFormat::kJsonl;
  out.source = source;
  std::unordered_map<std::string, int> seen{{"meta", 1}};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ordered_json v;
    try {
      v = parse_json(lines[i].text, source);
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
    const std::vector<Line> lines = nonblank_lines(text);
    if (lines.size() > 1) {
      bool first_is_object = false;
      try {
        first_is_object = parse_json(lines.front().text, source).is_object();
      } catch (const ordered_json::parse_error&) {
      }
      if (first_is_object) {
        return from_json_lines(lines, source);
      }
    }
    throw SpecError(source, "", "", json_error(whole, text, 1));
  }
}

// ---- CSV (io/csv.hpp parses it) ------------------------------------------------------------

FieldValue csv_leaf(const std::string& cell) {
  FieldValue f;
  f.text = cell;
  double x = 0.0;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  const auto [end, ec] = std::from_chars(first, last, x);
  if (!cell.empty() && ec == std::errc() && end == last && std::isfinite(x)) {
    f.kind = FieldValue::Kind::kNumber;
    f.number = x;
  } else {
    f.kind = FieldValue::Kind::kString;
  }
  return f;
}

// The CSV header of an output: no column twice. @throw SpecError.
void check_csv_header(const std::vector<std::string>& header, const std::string& source) {
  for (std::size_t j = 0; j < header.size(); ++j) {
    if (std::find(header.begin(), header.begin() + static_cast<std::ptrdiff_t>(j), header[j]) !=
        header.begin() + static_cast<std::ptrdiff_t>(j)) {
      throw SpecError(source, "", "",
                      fmt::format("CSV header: column \"{}\" appears twice", header[j]));
    }
  }
}

void check_csv_rows(const std::vector<CsvRow>& rows, const std::string& source) {
  const std::size_t width = rows.front().fields.size();
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].fields.size() != width) {
      throw SpecError(source, "", "",
                      fmt::format("malformed CSV at line {}: ragged row of {} fields, the header "
                                  "has {}",
                                  rows[r].line, rows[r].fields.size(), width));
    }
  }
}

// How the rows of a CSV output map to records: the case column, the columns that tell the rows
// of one case apart (strategy, solution, phase, in key order), and whether rows are indexed
// within their group ([k]), as they are as soon as any group holds several rows.
struct CsvLayout {
  std::size_t case_column = 0;
  std::vector<std::size_t> key_columns;
  bool indexed = false;

  std::string group_of(const CsvRow& row) const {
    std::string prefix;
    for (std::size_t c : key_columns) {
      if (!row.fields[c].empty()) {
        prefix += (prefix.empty() ? "" : ".") + row.fields[c];
      }
    }
    return prefix;
  }
  bool is_key(std::size_t c) const {
    return c == case_column ||
           std::find(key_columns.begin(), key_columns.end(), c) != key_columns.end();
  }
};

CsvLayout csv_layout(const std::vector<CsvRow>& rows, const std::string& source) {
  const std::vector<std::string>& header = rows.front().fields;
  auto column = [&](const char* name) -> std::optional<std::size_t> {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      return std::nullopt;
    }
    return static_cast<std::size_t>(it - header.begin());
  };
  const auto case_column = column("case");
  if (!case_column) {
    throw SpecError(source, "", "", kNotAnOutput);
  }
  CsvLayout layout;
  layout.case_column = *case_column;
  for (const char* name : {"strategy", "solution", "phase"}) {
    if (const auto c = column(name)) {
      layout.key_columns.push_back(*c);
    }
  }
  return layout;
}

// Whether any group of rows of one case holds several rows (rows already checked for width).
bool rows_indexed(const std::vector<CsvRow>& rows, const CsvLayout& layout) {
  std::map<std::pair<std::string, std::string>, std::size_t> group_size;
  bool indexed = false;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    indexed |= ++group_size[{rows[r].fields[layout.case_column], layout.group_of(rows[r])}] > 1;
  }
  return indexed;
}

OutputRecords parse_csv_output(std::string_view text, const std::string& source) {
  const std::vector<CsvRow> rows = parse_csv(text, source);
  if (rows.empty()) {
    throw SpecError(source, "", "", kNotAnOutput);
  }
  const std::vector<std::string>& header = rows.front().fields;
  check_csv_header(header, source);
  CsvLayout layout = csv_layout(rows, source);
  check_csv_rows(rows, source);
  layout.indexed = rows_indexed(rows, layout);
  OutputRecords out;
  out.format = OutputFormat::kCsv;
  out.source = source;
  std::unordered_map<std::string, std::size_t> record_of;
  std::vector<std::unordered_map<std::string, int>> seen;
  std::map<std::pair<std::string, std::string>, std::size_t> next_index;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const CsvRow& row = rows[r];
    const std::string& label = row.fields[layout.case_column];
    auto [it, inserted] = record_of.try_emplace(label, out.records.size());
    if (inserted) {
      out.records.push_back({label, {}});
      seen.emplace_back();
    }
    std::string base = layout.group_of(row);
    if (layout.indexed) {
      base = fmt::format("{}[{}]", base.empty() ? "row" : base, next_index[{label, base}]++);
    }
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (!layout.is_key(c)) {
        add_field(out.records[it->second].fields, seen[it->second],
                  base.empty() ? header[c] : base + "." + header[c], csv_leaf(row.fields[c]));
      }
    }
  }
  return out;
}

// ---- Comparison -----------------------------------------------------------------------------

std::string display(const FieldValue& v) {
  if (v.kind == FieldValue::Kind::kString) {
    return nlohmann::json(v.text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  return v.text;
}

//! The key without trailing array indices, then its part after the last dot.
std::string last_component(const std::string& key) {
  std::string k = key;
  while (!k.empty() && k.back() == ']') {
    const auto open = k.rfind('[');
    if (open == std::string::npos) {
      break;
    }
    k.erase(open);
  }
  const auto dot = k.rfind('.');
  return dot == std::string::npos ? k : k.substr(dot + 1);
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
  return parse_csv_output(body, source);
}

OutputRecords read_output(const std::string& path) {
  return parse_output(read_input_file(path, "an apogee output file", kMaxOutputFileBytes), path);
}

namespace {
// `pattern` names `key`: the same path, a path above it (followed by '.' or '['), its last
// component, or its last components (`search.status` names `constant_q.search.status`).
bool key_matches(const std::string& key, const std::string& pattern) {
  if (pattern.empty()) {
    return false;
  }
  if (key == pattern) {
    return true;
  }
  if (key.size() > pattern.size() && key.compare(0, pattern.size(), pattern) == 0 &&
      (key[pattern.size()] == '.' || key[pattern.size()] == '[')) {
    return true;
  }
  const std::size_t tail = key.size() - pattern.size();
  if (key.size() > pattern.size() && key.compare(tail, pattern.size(), pattern) == 0 &&
      key[tail - 1] == '.') {
    return true;
  }
  return last_component(key) == pattern;
}
}  // namespace

bool is_ignored(const std::string& key, const CompareOptions& options) {
  auto matches = [&](const std::string& k) { return key_matches(key, k); };
  return matches("meta.tool_version") ||
         std::any_of(options.ignore.begin(), options.ignore.end(), matches);
}

double rtol_of(const std::string& key, const CompareOptions& options) {
  double rtol = options.rtol;
  std::size_t longest = 0;
  for (const auto& [pattern, tolerance] : options.field_rtol) {
    if (pattern.size() > longest && key_matches(key, pattern)) {
      longest = pattern.size();
      rtol = tolerance;
    }
  }
  return rtol;
}

namespace {

// Compares the fields of one record present in both outputs.
void compare_record(const OutputRecord& e, const OutputRecord& a, const CompareOptions& options,
                    CompareResult& result) {
  std::unordered_map<std::string, const FieldValue*> actual_fields;
  for (const auto& [key, value] : a.fields) {
    actual_fields.emplace(key, &value);
  }
  std::unordered_map<std::string, bool> expected_keys;
  for (const auto& [key, ev] : e.fields) {
    expected_keys.emplace(key, true);
    if (is_ignored(key, options)) {
      continue;
    }
    const auto af = actual_fields.find(key);
    if (af == actual_fields.end()) {
      result.differences.push_back({e.label, key, display(ev), "(missing)", {}});
      continue;
    }
    ++result.fields_compared;
    const FieldValue& av = *af->second;
    using K = FieldValue::Kind;
    if (ev.kind == K::kNumber && av.kind == K::kNumber) {
      const double diff = std::fabs(av.number - ev.number);
      if (ev.number == av.number ||
          diff <= options.atol + rtol_of(key, options) * std::fabs(ev.number)) {
        continue;
      }
      const double rel =
          ev.number != 0.0 ? diff / std::fabs(ev.number) : std::numeric_limits<double>::infinity();
      result.differences.push_back({e.label, key, display(ev), display(av), rel});
    } else if (ev.kind != av.kind || ev.text != av.text) {
      result.differences.push_back({e.label, key, display(ev), display(av), {}});
    }
  }
  for (const auto& [key, av] : a.fields) {
    if (!expected_keys.count(key) && !is_ignored(key, options)) {
      result.differences.push_back({e.label, key, "(missing)", display(av), {}});
    }
  }
}

}  // namespace

namespace {

// The bookkeeping fields of an output, as the code describes its schema (bookkeeping_fields):
// not the file's own meta.bookkeeping list, so that a regenerated file cannot widen what its
// comparison ignores. An output without meta (CSV) gets those of every schema.
std::vector<std::string> bookkeeping_of(const OutputRecords& output) {
  for (const auto& r : output.records) {
    if (r.label != "meta")
      continue;
    for (const auto& [key, value] : r.fields) {
      if (key == "meta.schema" && value.kind == FieldValue::Kind::kString)
        return bookkeeping_fields(value.text);
    }
  }
  std::vector<std::string> all;
  for (const char* schema : {kOptimizeSchema, kSimulateSchema, kCurveSchema, kDispersionSchema,
                             kSizeSchema}) {
    for (std::string& f : bookkeeping_fields(schema)) {
      if (std::find(all.begin(), all.end(), f) == all.end())
        all.push_back(std::move(f));
    }
  }
  return all;
}

}  // namespace

CompareResult compare_outputs(const OutputRecords& expected, const OutputRecords& actual,
                              const CompareOptions& options_given) {
  CompareOptions options = options_given;
  if (options.ignore_bookkeeping) {
    const std::vector<std::string> b = bookkeeping_of(expected);
    options.ignore.insert(options.ignore.end(), b.begin(), b.end());
  }
  const bool expected_csv = expected.format == OutputFormat::kCsv;
  if (expected_csv != (actual.format == OutputFormat::kCsv)) {
    throw SpecError(actual.source, "", "",
                    fmt::format("is {} but {} is {}: compare outputs of the same format (JSON and "
                                "JSON Lines compare with each other)",
                                output_format_name(actual.format), expected.source,
                                output_format_name(expected.format)));
  }
  CompareResult result;
  auto whole = [](const std::string& label) { return label == "meta" ? "(meta)" : "(case)"; };
  std::unordered_map<std::string, const OutputRecord*> actual_records;
  for (const auto& r : actual.records) {
    actual_records.emplace(r.label, &r);
  }
  std::unordered_map<std::string, bool> expected_labels;
  for (const auto& e : expected.records) {
    expected_labels.emplace(e.label, true);
    const auto found = actual_records.find(e.label);
    if (found == actual_records.end()) {
      result.differences.push_back({e.label, whole(e.label), "(present)", "(missing)", {}});
      continue;
    }
    if (e.label != "meta") {
      ++result.cases_compared;
    }
    compare_record(e, *found->second, options, result);
  }
  for (const auto& a : actual.records) {
    if (!expected_labels.count(a.label)) {
      result.differences.push_back({a.label, whole(a.label), "(missing)", "(present)", {}});
    }
  }
  return result;
}

std::string format_difference(const Difference& d) {
  std::string rel = "-";
  if (d.relative) {
    rel = std::isfinite(*d.relative) ? fmt::format("{:.1e}", *d.relative) : "inf";
  }
  return fmt::format("{}  {}  expected {}  actual {}  rel {}",
                     d.case_label == "meta" ? std::string("meta") : "case " + d.case_label, d.key,
                     d.expected, d.actual, rel);
}

}  // namespace apogee

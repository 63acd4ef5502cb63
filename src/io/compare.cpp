// The comparator of `apogee compare`: which keys are ignored and with what tolerance, and two
// outputs' records compared field by field.

#include "apogee/io/compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apogee/core/error.hpp"
#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"

namespace apogee {

namespace {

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

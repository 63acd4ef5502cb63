// The comparator of `apogee compare`: two outputs' records compared field by field, numbers
// within their tolerance (widened by a field's error estimate), strings exactly but for the
// numbers in them; the outputs must be of the same kind and format. Which keys are ignored and
// with what tolerance is compare_keys.cpp.

#include "apogee/io/compare.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apogee/core/error.hpp"
#include "apogee/io/input_file.hpp"
#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"
#include "compare_keys.hpp"

namespace apogee {

namespace {

using compare_keys::CompiledKeys;
using compare_keys::Components;

std::string display(const FieldValue& v) {
  if (v.kind == FieldValue::Kind::kString) {
    return nlohmann::json(v.text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  return v.text;
}

double relative_difference(double expected, double actual) {
  const double diff = std::fabs(actual - expected);
  if (diff == 0.0)
    return 0.0;
  return expected != 0.0 ? diff / std::fabs(expected) : std::numeric_limits<double>::infinity();
}

using FieldMap = std::unordered_map<std::string, const FieldValue*>;

FieldMap field_map(const OutputRecord& r) {
  FieldMap map;
  for (const auto& [key, value] : r.fields)
    map.emplace(key, &value);
  return map;
}

//! The number at `key` of a record's fields, if it is one.
std::optional<double> number_at(const FieldMap& fields, const std::string& key) {
  const auto it = fields.find(key);
  if (it == fields.end() || it->second->kind != FieldValue::Kind::kNumber)
    return std::nullopt;
  return it->second->number;
}

//! One record of each output, for the tolerances of its numbers: the expected field values and
//! the actual ones, and for each estimated field the key of its error estimate (in either).
struct RecordPair {
  FieldMap expected, actual;
  std::unordered_map<std::string, std::string> estimate_of;  // estimated key -> estimate key

  RecordPair(const OutputRecord& e, const OutputRecord& a)
      : expected(field_map(e)), actual(field_map(a)) {
    for (const OutputRecord* r : {&e, &a}) {
      for (const auto& [key, value] : r->fields) {
        if (std::string x = estimated_key(key); !x.empty())
          estimate_of.emplace(std::move(x), key);
      }
    }
  }
};

//! What a comparison holds throughout: its options and their keys parsed once.
struct Comparison {
  const CompareOptions& options;
  const CompiledKeys& keys;
  CompareResult& result;

  //! The base tolerance of the number `key` (its components `parts`) with expected value `a`.
  double base(const Components& parts, double a) const {
    return options.atol + keys.rtol(parts) * std::fabs(a);
  }

  //! The tolerance of the number `key` with expected value `a` (CompareOptions::
  //! use_error_estimates).
  double tolerance(const std::string& key, const Components& parts, double a,
                   const RecordPair& pair) const {
    double t = base(parts, a);
    if (!options.use_error_estimates)
      return t;
    if (const std::string x = estimated_key(key); !x.empty()) {  // an estimate: X's tolerance
      if (const auto ax = number_at(pair.expected, x))
        t = std::max(t, base(compare_keys::split(x), *ax));
      return t;
    }
    const auto e = pair.estimate_of.find(key);
    if (e == pair.estimate_of.end())
      return t;
    const double ee = std::fabs(number_at(pair.expected, e->second).value_or(0.0));
    const double ea = std::fabs(number_at(pair.actual, e->second).value_or(0.0));
    return std::max(t, kErrorEstimateFactor * std::max(ee, ea));
  }

  // Compares one field present in both records; appends a difference if they differ.
  void field(const OutputRecord& r, const std::string& key, const Components& parts,
             const FieldValue& ev, const FieldValue& av, const RecordPair& pair) const {
    using K = FieldValue::Kind;
    std::optional<double> relative;
    if (ev.kind == K::kNumber && av.kind == K::kNumber) {
      if (ev.number == av.number ||
          std::fabs(av.number - ev.number) <= tolerance(key, parts, ev.number, pair))
        return;
      relative = relative_difference(ev.number, av.number);
    } else if (ev.kind == K::kString && av.kind == K::kString) {
      if (ev.text == av.text)
        return;
      const TextComparison c =
          compare_text_numbers(ev.text, av.text, keys.rtol(parts), options.atol);
      if (c.within)
        return;
      if (c.same_words)
        relative = c.relative;
    } else if (ev.kind == av.kind && ev.text == av.text) {
      return;
    }
    result.differences.push_back({r.label, key, display(ev), display(av), relative, r.kind});
  }

  // Compares the fields of one record present in both outputs.
  void record(const OutputRecord& e, const OutputRecord& a) const {
    const RecordPair pair(e, a);
    for (const auto& [key, ev] : e.fields) {
      const Components parts = compare_keys::split(key);
      if (keys.ignored(parts))
        continue;
      const auto af = pair.actual.find(key);
      if (af == pair.actual.end()) {
        result.differences.push_back({e.label, key, display(ev), "(missing)", {}, e.kind});
        continue;
      }
      ++result.fields_compared;
      field(e, key, parts, ev, *af->second, pair);
    }
    for (const auto& [key, av] : a.fields) {
      if (!pair.expected.count(key) && !keys.ignored(compare_keys::split(key)))
        result.differences.push_back({e.label, key, "(missing)", display(av), {}, e.kind});
    }
  }
};

// The bookkeeping fields of an output, as the code describes its schema (bookkeeping_fields):
// not the file's own meta.bookkeeping list, so that a regenerated file cannot widen what its
// comparison ignores. An output of unknown schema gets those of every schema.
std::vector<std::string> bookkeeping_of(const OutputRecords& output) {
  if (!output.schema.empty())
    return bookkeeping_fields(output.schema);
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

// "an optimize", "a simulate".
std::string with_article(const std::string& noun) {
  const bool vowel = !noun.empty() && std::string_view("aeiou").find(noun[0]) != std::string_view::npos;
  return (vowel ? "an " : "a ") + noun;
}

// Outputs of one kind and format, else SpecError naming both files.
void check_comparable(const OutputRecords& expected, const OutputRecords& actual) {
  if (!expected.schema.empty() && !actual.schema.empty() && expected.schema != actual.schema) {
    throw SpecError(actual.source, "", "",
                    fmt::format("{} output, but {} is {} output: different kinds of output are "
                                "not compared",
                                with_article(output_kind_name(actual.schema)),
                                quoted_text(expected.source),
                                with_article(output_kind_name(expected.schema))));
  }
  if ((expected.format == OutputFormat::kCsv) != (actual.format == OutputFormat::kCsv)) {
    throw SpecError(actual.source, "", "",
                    fmt::format("is {} but {} is {}: compare outputs of the same format (JSON and "
                                "JSON Lines compare with each other)",
                                output_format_name(actual.format), quoted_text(expected.source),
                                output_format_name(expected.format)));
  }
}

const char* whole_record_key(OutputRecord::Kind kind) {
  switch (kind) {
    case OutputRecord::Kind::kMeta:
      return "(meta)";
    case OutputRecord::Kind::kStrategy:
      return "(strategy)";
    case OutputRecord::Kind::kCase:
      break;
  }
  return "(case)";
}

std::string record_id(const OutputRecord& r) {
  return fmt::format("{}:{}", static_cast<int>(r.kind), r.label);
}

}  // namespace

// ---- numbers in text -------------------------------------------------------------------------

namespace {

bool word_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.';
}

//! A string cut at its numbers: words[i] precedes numbers[i]; words has one more entry.
struct Tokens {
  std::vector<std::string_view> words;
  std::vector<double> numbers;
};

Tokens tokens(std::string_view text) {
  Tokens t;
  std::size_t word_start = 0, i = 0;
  while (i < text.size()) {
    const char c = text[i];
    const bool may_start = (i == 0 || !word_char(text[i - 1])) &&
                           (std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '-' ||
                            c == '.');
    double x = 0.0;
    const auto [end, ec] = may_start ? std::from_chars(text.data() + i, text.data() + text.size(), x)
                                     : std::from_chars_result{text.data() + i, std::errc::invalid_argument};
    if (!may_start || ec != std::errc() || !std::isfinite(x)) {
      ++i;
      continue;
    }
    t.words.push_back(text.substr(word_start, i - word_start));
    t.numbers.push_back(x);
    i = static_cast<std::size_t>(end - text.data());
    word_start = i;
  }
  t.words.push_back(text.substr(word_start));
  return t;
}

}  // namespace

TextComparison compare_text_numbers(std::string_view expected, std::string_view actual,
                                    double rtol, double atol) {
  const Tokens e = tokens(expected), a = tokens(actual);
  TextComparison c;
  c.same_words = e.words == a.words && e.numbers.size() == a.numbers.size();
  if (!c.same_words)
    return c;
  c.within = true;
  for (std::size_t i = 0; i < e.numbers.size(); ++i) {
    c.relative = std::max(c.relative, relative_difference(e.numbers[i], a.numbers[i]));
    c.within = c.within && std::fabs(a.numbers[i] - e.numbers[i]) <= atol + rtol * std::fabs(e.numbers[i]);
  }
  return c;
}

// ---- outputs ---------------------------------------------------------------------------------

std::string output_kind_name(const std::string& schema) {
  if (schema.empty())
    return "unknown";
  return schema.rfind("apogee.", 0) == 0 ? schema.substr(7) : quoted_text(schema);
}

CompareResult compare_outputs(const OutputRecords& expected, const OutputRecords& actual,
                              const CompareOptions& options_given) {
  check_comparable(expected, actual);
  CompareOptions options = options_given;
  if (options.ignore_bookkeeping) {
    const std::vector<std::string> b = bookkeeping_of(expected.schema.empty() ? actual : expected);
    options.ignore.insert(options.ignore.end(), b.begin(), b.end());
  }
  CompareResult result;
  const CompiledKeys keys(options);
  const Comparison comparison{options, keys, result};
  std::unordered_map<std::string, const OutputRecord*> actual_records;
  for (const auto& r : actual.records)
    actual_records.emplace(record_id(r), &r);
  std::unordered_map<std::string, bool> expected_ids;
  for (const auto& e : expected.records) {
    expected_ids.emplace(record_id(e), true);
    const auto found = actual_records.find(record_id(e));
    if (found == actual_records.end()) {
      result.differences.push_back(
          {e.label, whole_record_key(e.kind), "(present)", "(missing)", {}, e.kind});
      continue;
    }
    if (e.kind != OutputRecord::Kind::kMeta)
      ++result.cases_compared;
    comparison.record(e, *found->second);
  }
  for (const auto& a : actual.records) {
    if (!expected_ids.count(record_id(a))) {
      result.differences.push_back(
          {a.label, whole_record_key(a.kind), "(missing)", "(present)", {}, a.kind});
    }
  }
  return result;
}

std::string format_difference(const Difference& d) {
  std::string rel = "-";
  if (d.relative) {
    rel = std::isfinite(*d.relative) ? fmt::format("{:.1e}", *d.relative) : "inf";
  }
  std::string record = "meta";
  if (d.record == OutputRecord::Kind::kCase)
    record = "case " + d.case_label;
  else if (d.record == OutputRecord::Kind::kStrategy)
    record = "strategy " + d.case_label;
  return fmt::format("{}  {}  expected {}  actual {}  rel {}", record, d.key, d.expected,
                     d.actual, rel);
}

}  // namespace apogee

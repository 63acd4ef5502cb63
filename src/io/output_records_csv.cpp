// An apogee output read as records, CSV: the rows of each case (or, without a case column, of
// each strategy) keyed by the columns that tell them apart (strategy, solution, phase,
// quantity) and, where a group holds several rows, their index; the output's kind told by its
// columns.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/io/csv.hpp"
#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"
#include "output_records_build.hpp"

namespace apogee::records {

namespace {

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

// How the rows of a CSV output map to records: the record column (the case; the strategy in the
// outputs of dispersion and size, which have no case), the columns that tell the rows of one
// record apart (strategy, solution, phase, quantity, in key order), and whether rows are
// indexed within their group ([k]), as they are as soon as any group holds several rows.
struct CsvLayout {
  std::size_t case_column = 0;
  OutputRecord::Kind kind = OutputRecord::Kind::kCase;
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
  CsvLayout layout;
  if (const auto c = column("case")) {
    layout.case_column = *c;
  } else if (const auto s = column("strategy")) {
    layout.case_column = *s;
    layout.kind = OutputRecord::Kind::kStrategy;
  } else {
    throw SpecError(source, "", "", kNotAnOutput);
  }
  for (const char* name : {"strategy", "solution", "phase", "quantity"}) {
    const auto c = column(name);
    if (c && *c != layout.case_column) {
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

}  // namespace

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
  out.schema = csv_schema(header);
  std::unordered_map<std::string, std::size_t> record_of;
  std::vector<std::unordered_map<std::string, int>> seen;
  std::map<std::pair<std::string, std::string>, std::size_t> next_index;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const CsvRow& row = rows[r];
    const std::string& label = row.fields[layout.case_column];
    auto [it, inserted] = record_of.try_emplace(label, out.records.size());
    if (inserted) {
      out.records.push_back({layout.kind, label, {}});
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

}  // namespace apogee::records

namespace apogee {

std::string csv_schema(const std::vector<std::string>& header) {
  // A column only that output's description has (tests/cli/test_compare.sh reads each real
  // output's kind back).
  static constexpr std::pair<const char*, const char*> kSignatures[] = {
      {"t_s", kSimulateSchema},        {"solution", kSimulateSchema},
      {"phi_percent", kCurveSchema},   {"quantity", kDispersionSchema},
      {"target_apogee_m", kSizeSchema}, {"search_status", kOptimizeSchema}};
  for (const auto& [column, schema] : kSignatures) {
    if (std::find(header.begin(), header.end(), column) != header.end())
      return schema;
  }
  return "";
}

}  // namespace apogee

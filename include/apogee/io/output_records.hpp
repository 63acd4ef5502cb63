#pragma once
// An apogee output read as records, the input of `apogee compare`: an output (JSON, JSON Lines
// or CSV, told apart by content) is flattened to records, one per case (the "case" field) or,
// in the outputs of dispersion and size, one per strategy (the "strategy" field); the JSON
// "meta" object and the other top-level keys are the record "meta". Each record is a list of
// leaf fields keyed by their path inside it (`constant_q.apogee_m`, `series.t_s[3]`,
// `meta.tool_version`; CSV: `STRATEGY.PHASE[ROW].COLUMN` or `QUANTITY.COLUMN`, the parts
// present). The output's kind is its schema: meta.schema, or for CSV told by its columns.

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace apogee {

enum class OutputFormat { kJson, kJsonl, kCsv };
const char* output_format_name(OutputFormat format);

//! One leaf of an output. `text` is the value as printed (numbers: shortest round-trip text
//! for JSON, the cell itself for CSV; strings: unquoted).
struct FieldValue {
  enum class Kind { kNumber, kString, kBool, kNull, kEmptyArray, kEmptyObject };
  Kind kind = Kind::kString;
  double number = 0.0;  //!< for kNumber
  std::string text;
};

struct OutputRecord {
  enum class Kind { kMeta, kCase, kStrategy };
  Kind kind = Kind::kCase;
  std::string label;  //!< the case ("0", "1", ...), the strategy (its JSON name) or "meta"
  std::vector<std::pair<std::string, FieldValue>> fields;  //!< in file order
};

struct OutputRecords {
  OutputFormat format = OutputFormat::kJson;
  std::string source;  //!< file name, for messages
  //! The output's schema ("apogee.optimize", ...): meta.schema; for CSV, which has no meta,
  //! told by a column only that output has (csv_schema). Empty when unknown.
  std::string schema;
  std::vector<OutputRecord> records;  //!< the meta record first (JSON, JSON Lines), then cases
};

//! The schema of a CSV output from its header: the output whose columns hold `t_s` or
//! `solution` (simulate), `phi_percent` (curve), `quantity` (dispersion), `target_apogee_m`
//! (size) or `search_status` (optimize); empty when none does.
std::string csv_schema(const std::vector<std::string>& header);

//! Reads an apogee output from text; `source` names it in messages.
//! @throw SpecError naming `source`: malformed JSON (with line and column), a CSV with ragged
//! rows or bad quoting (RFC 4180), or text that is no apogee output.
OutputRecords parse_output(std::string_view text, const std::string& source);
//! parse_output of a file's contents. @throw SpecError naming `path` if it cannot be read.
OutputRecords read_output(const std::string& path);

}  // namespace apogee

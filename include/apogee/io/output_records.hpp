#pragma once
// An apogee output read as records, the input of `apogee compare`: an output (JSON, JSON Lines
// or CSV, told apart by content) is flattened to records, one per case (the "case" field; the
// JSON "meta" object is the record "meta"), each a list of leaf fields keyed by their path
// inside the case (`constant_q.apogee_m`, `series.t_s[3]`, `meta.tool_version`; CSV:
// `STRATEGY.PHASE[ROW].COLUMN`, the parts present).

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
  std::string label;                                       //!< the case ("0", "1", ...) or "meta"
  std::vector<std::pair<std::string, FieldValue>> fields;  //!< in file order
};

struct OutputRecords {
  OutputFormat format = OutputFormat::kJson;
  std::string source;                 //!< file name, for messages
  std::vector<OutputRecord> records;  //!< the meta record first (JSON, JSON Lines), then cases
};

//! Reads an apogee output from text; `source` names it in messages.
//! @throw SpecError naming `source`: malformed JSON (with line and column), a CSV with ragged
//! rows or bad quoting (RFC 4180), or text that is no apogee output.
OutputRecords parse_output(std::string_view text, const std::string& source);
//! parse_output of a file's contents. @throw SpecError naming `path` if it cannot be read.
OutputRecords read_output(const std::string& path);

}  // namespace apogee

#pragma once
// Regression check of apogee outputs: `apogee compare EXPECTED ACTUAL`.
//
// An output (JSON, JSON Lines or CSV, told apart by content) is flattened to records: one
// per case (the "case" field; the JSON "meta" object is the record "meta"), each a list of
// leaf fields keyed by their path inside the case (`constant_q.apogee_m`, `series.t_s[3]`,
// `meta.tool_version`; CSV: `STRATEGY.PHASE[ROW].COLUMN`, the parts present). Two outputs are
// compared record by record and field by field.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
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

struct CompareOptions {
  double rtol = 1e-9;  //!< numbers match when |a - b| <= atol + rtol |a|, a the expected value
  double atol = 0.0;
  //! Keys not compared, each a full path (`constant_q.search.evaluations`, also matching what
  //! lies below it: `constant_q.search`), a last component (`evaluations`, `t_s` for every
  //! `series.t_s[i]`) or the last components (`search.status`). `meta.tool_version` is always
  //! ignored.
  std::vector<std::string> ignore;
  //! Relative tolerances of some keys (matched as `ignore`, the longest matching key winning),
  //! replacing rtol for them: e.g. {"optimal", 1e-4}, {"optimal.apogee_m", 1e-7}.
  std::vector<std::pair<std::string, double>> field_rtol;
  //! Ignore the solver's bookkeeping (fields that record how a result was found, not what it
  //! is: evaluation counts, status words, NLopt codes, residuals, the tool version): those the
  //! code's description of the expected output's schema flags (bookkeeping_fields in
  //! output_meta.hpp; for an output without meta, every schema's), not the file's own list.
  bool ignore_bookkeeping = true;
};

//! True if `key` is ignored by `options` (see CompareOptions::ignore).
bool is_ignored(const std::string& key, const CompareOptions& options);
//! The relative tolerance of `key`: that of the longest matching field_rtol entry, else rtol.
double rtol_of(const std::string& key, const CompareOptions& options);

//! One difference. A missing or extra case has the key "(case)"; a missing or extra field or
//! case shows "(missing)" on the side that lacks it ("(present)" for a whole case).
struct Difference {
  std::string case_label;  //!< as OutputRecord::label
  std::string key;
  std::string expected;  //!< display text: numbers as printed, strings JSON-quoted
  std::string actual;
  std::optional<double> relative;  //!< |a - b| / |a| for two numbers (infinite if a = 0)
};

struct CompareResult {
  std::vector<Difference> differences;
  std::size_t fields_compared = 0;  //!< fields present in both and not ignored
  std::size_t cases_compared = 0;   //!< case records present in both (the meta record aside)
  bool match() const { return differences.empty(); }
};

//! Compares two outputs. JSON and JSON Lines compare with each other (they flatten alike);
//! CSV only with CSV. @throw SpecError if one is CSV and the other is not.
CompareResult compare_outputs(const OutputRecords& expected, const OutputRecords& actual,
                              const CompareOptions& options_given = {});

//! One line for a difference: `case 3  constant_q.apogee_m  expected 35447.38  actual
//! 35448.1  rel 2.0e-05` (`meta  ...` for the meta record, `rel -` when not two numbers).
std::string format_difference(const Difference& d);

}  // namespace apogee

#pragma once
// The comparator of `apogee compare EXPECTED ACTUAL`: two outputs read as records
// (output_records.hpp) compared record by record and field by field, within tolerances, the
// bookkeeping and the keys asked for left out.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apogee/io/output_records.hpp"

namespace apogee {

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

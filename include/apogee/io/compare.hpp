#pragma once
// The comparator of `apogee compare EXPECTED ACTUAL`: two outputs read as records
// (output_records.hpp) compared record by record and field by field, within tolerances, the
// bookkeeping and the keys asked for left out.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "apogee/io/output_records.hpp"

namespace apogee {

//! How much of a field's own error estimate widens its tolerance (CompareOptions::
//! use_error_estimates): three times the estimate, the project's usual margin on an estimate.
inline constexpr double kErrorEstimateFactor = 3.0;

struct CompareOptions {
  double rtol = 1e-9;  //!< numbers match when |a - b| <= atol + rtol |a|, a the expected value
  double atol = 0.0;
  //! Keys not compared, each a pattern of dotted components that matches a key when they
  //! appear in it as a run of consecutive components, anywhere (key_matches): a full path
  //! (`constant_q.search.evaluations`, `constant_q.search` for what lies below it), a name
  //! (`loads` for every strategy's loads, `t_s` for every `series.t_s[i]`) or a few components
  //! (`search.status`). `meta.tool_version` is always ignored.
  std::vector<std::string> ignore;
  //! Relative tolerances of some keys (patterns as `ignore`), replacing rtol for them; the most
  //! specific matching pattern (most components; then the last given) wins: e.g.
  //! {"optimal", 1e-4}, {"optimal.apogee_m", 1e-7}.
  std::vector<std::pair<std::string, double>> field_rtol;
  //! Ignore the solver's bookkeeping (fields that record how a result was found, not what it
  //! is: evaluation counts, status words, NLopt codes, residuals, the tool version): those the
  //! code's description of the expected output's schema flags (bookkeeping_fields in
  //! output_meta.hpp; for an output of unknown schema, every schema's), not the file's own list.
  bool ignore_bookkeeping = true;
  //! Let a field's error estimate widen its tolerance: a number X with a sibling estimate
  //! (estimated_key: `apogee_error_estimate_m` estimates the `apogee_m` beside it) matches
  //! within max(atol + rtol_X |a|, kErrorEstimateFactor max(|e_expected|, |e_actual|)), and the
  //! two estimates match when they differ by no more than X's own tolerance atol + rtol_X |a|
  //! (an estimate is known only to its order; what matters is whether it moves X). Off: every
  //! number against atol + rtol |a| alone.
  bool use_error_estimates = true;
};

//! True if the dotted components of `pattern` appear as consecutive components of `key`. A
//! component's array indices are ignored unless the pattern's component gives them:
//! `series.t_s` and `t_s` match `series.t_s[3]`, `t_s[3]` matches only that element;
//! `loads` matches `constant_q.loads.max_mach`. An empty pattern, or one with an empty
//! component (`a..b`), matches nothing.
bool key_matches(const std::string& key, const std::string& pattern);
//! True if `pattern` can match a key: not empty, no component empty and each a name before
//! its indices (not "a..b", "a.", "[3]").
bool valid_key_pattern(const std::string& pattern);
//! True if `key` is ignored by `options` (see CompareOptions::ignore).
bool is_ignored(const std::string& key, const CompareOptions& options);
//! The relative tolerance of `key`: that of the most specific matching field_rtol entry (most
//! components; then the last given), else rtol.
double rtol_of(const std::string& key, const CompareOptions& options);
//! The key of the field the error estimate `key` estimates: its last component without
//! "_error_estimate" (`constant_q.apogee_error_estimate_m` -> `constant_q.apogee_m`); empty
//! when `key` is no error estimate.
std::string estimated_key(const std::string& key);

//! Two strings compared with their numbers apart: the text between the numbers must be equal
//! and the numbers as many, each pair within atol + rtol |expected|. A number is what
//! std::from_chars reads (a sign, digits, a point, an exponent) where it starts a token: not
//! after a letter, a digit, '_' or '.' (`M1670` and `t_s2` are words).
struct TextComparison {
  bool same_words = false;  //!< equal but for their numbers, as many of them
  bool within = false;      //!< ... and each pair of numbers within its tolerance
  double relative = 0.0;    //!< the largest |a - b| / |a| of a pair (infinite where a = 0)
};
TextComparison compare_text_numbers(std::string_view expected, std::string_view actual,
                                    double rtol, double atol);

//! One difference. A missing or extra record has the key "(case)" (a strategy's "(strategy)",
//! the meta record's "(meta)"); a missing or extra field or record shows "(missing)" on the
//! side that lacks it ("(present)" for a whole record).
struct Difference {
  std::string case_label;  //!< as OutputRecord::label
  std::string key;
  std::string expected;  //!< display text: numbers as printed, strings JSON-quoted
  std::string actual;
  //! |a - b| / |a| for two numbers (infinite if a = 0), or the largest of a string's numbers
  std::optional<double> relative;
  OutputRecord::Kind record = OutputRecord::Kind::kCase;
};

struct CompareResult {
  std::vector<Difference> differences;
  std::size_t fields_compared = 0;  //!< fields present in both and not ignored
  std::size_t cases_compared = 0;   //!< case or strategy records present in both (not meta)
  bool match() const { return differences.empty(); }
};

//! The kind of output a schema names, as messages name it: "optimize" for apogee.optimize,
//! the schema itself when it is no apogee one, "unknown" when empty.
std::string output_kind_name(const std::string& schema);

//! Compares two outputs. JSON and JSON Lines compare with each other (they flatten alike);
//! CSV only with CSV. @throw SpecError naming both files: outputs of different kinds (their
//! schemas known and different: an optimize output against a simulate one), or one CSV and
//! the other not.
CompareResult compare_outputs(const OutputRecords& expected, const OutputRecords& actual,
                              const CompareOptions& options_given = {});

//! One line for a difference: `case 3  constant_q.apogee_m  expected 35447.38  actual
//! 35448.1  rel 2.0e-05` (`meta  ...` for the meta record, `strategy constant_q  ...` for a
//! strategy's, `rel -` when not numbers).
std::string format_difference(const Difference& d);

}  // namespace apogee

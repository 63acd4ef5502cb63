// apogee compare: the regression check of one apogee output against another.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "apogee/case/strategy.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/compare.hpp"
#include "apogee/io/input_file.hpp"
#include "subcommands.hpp"

namespace apogee::cli {
namespace {

struct CompareCliOptions {
  std::string expected, actual;
  CompareOptions compare;
  std::vector<std::string> tolerances;  // --tol KEY=R
  bool all_fields = false, strict = false, no_estimates = false;
};

// The text of an input: a file, or standard input for "-".
std::string input_text(const std::string& path) {
  return path == "-" ? read_standard_input("an apogee output", kMaxOutputFileBytes)
                     : read_input_file(path, "an apogee output file", kMaxOutputFileBytes);
}

std::string input_name(const std::string& path) {
  return path == "-" ? kStandardInputName : path;
}

// --strict: the two files byte for byte; the first difference by byte offset, line and column.
int compare_bytes(const CompareCliOptions& o, const std::string& e, const std::string& a) {
  if (e == a) {
    fmt::print(stderr, "apogee compare: identical ({} bytes)\n", e.size());
    return kExitSuccess;
  }
  std::size_t i = 0;
  while (i < e.size() && i < a.size() && e[i] == a[i])
    ++i;
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(e.begin(), e.begin() + i, '\n'));
  const std::size_t line_start = e.rfind('\n', i == 0 ? 0 : i - 1);
  const std::size_t column =
      i - (line_start == std::string::npos || i == 0 ? 0 : line_start + 1) + 1;
  fmt::print(stderr,
             "apogee compare: {} and {} differ at byte {} (line {}, column {}; sizes {} and {} "
             "bytes)\n",
             quoted_text(input_name(o.expected)), quoted_text(input_name(o.actual)), i, line,
             column, e.size(), a.size());
  return kExitDifferences;
}

// A number as the options take it: the whole text read by std::from_chars (no hex, no
// spaces, no "inf"), finite and >= 0.
std::optional<double> non_negative_number(const std::string& text) {
  double x = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, ec] = std::from_chars(text.data(), end, x);
  if (text.empty() || ec != std::errc() || stop != end || !std::isfinite(x) || x < 0.0)
    return std::nullopt;
  return x + 0.0;  // -0 as 0
}

// The CLI11 check of --rtol and --atol.
std::string finite_non_negative(const std::string& text) {
  if (non_negative_number(text))
    return {};
  return fmt::format("\"{}\" is not a finite number >= 0", quoted_text(text));
}

// --tol KEY=R into (KEY, R). @throw UsageError naming the option and the value.
std::vector<std::pair<std::string, double>> parse_tolerances(const std::vector<std::string>& t) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& item : t) {
    const std::string shown = quoted_text(item);
    const auto eq = item.find('=');
    if (eq == std::string::npos || item.find('=', eq + 1) != std::string::npos) {
      throw UsageError(
          fmt::format("--tol {}: expected KEY=R, one '=' (e.g. apogee_m=1e-6)", shown));
    }
    const std::string key = item.substr(0, eq);
    if (!valid_key_pattern(key)) {
      throw UsageError(
          fmt::format("--tol {}: KEY must be dotted names, none empty (e.g. loads or {}.apogee_m)",
                      shown, strategy_id(Strategy::kConstantQ)));
    }
    const auto r = non_negative_number(item.substr(eq + 1));
    if (!r)
      throw UsageError(fmt::format("--tol {}: R must be a finite number >= 0", shown));
    out.emplace_back(key, *r);
  }
  return out;
}

// --ignore KEY: each a pattern that can match. @throw UsageError naming it.
void check_ignored(const std::vector<std::string>& keys) {
  for (const std::string& key : keys) {
    if (!valid_key_pattern(key)) {
      throw UsageError(fmt::format(
          "--ignore \"{}\": KEY must be dotted names, none empty (e.g. loads or search.status)",
          quoted_text(key)));
    }
  }
}

// "3 cases", "1 strategy": the records compared, as the expected output holds them.
std::string records_text(const OutputRecords& expected, std::size_t n) {
  const bool strategies =
      std::any_of(expected.records.begin(), expected.records.end(),
                  [](const OutputRecord& r) { return r.kind == OutputRecord::Kind::kStrategy; });
  if (strategies)
    return fmt::format("{} {}", n, n == 1 ? "strategy" : "strategies");
  return fmt::format("{} {}", n, n == 1 ? "case" : "cases");
}

int run_compare(const CompareCliOptions& o) {
  if (o.expected == "-" && o.actual == "-")
    throw UsageError("only one of EXPECTED and ACTUAL can be standard input (-)");
  CompareOptions options = o.compare;
  options.field_rtol = parse_tolerances(o.tolerances);
  check_ignored(options.ignore);
  options.ignore_bookkeeping = !o.all_fields;
  options.use_error_estimates = !o.no_estimates;
  options.rtol += 0.0;  // -0 as 0
  options.atol += 0.0;
  const std::string expected_text = input_text(o.expected);
  const std::string actual_text = input_text(o.actual);
  if (o.strict)
    return compare_bytes(o, expected_text, actual_text);
  const OutputRecords expected = parse_output(expected_text, input_name(o.expected));
  const OutputRecords actual = parse_output(actual_text, input_name(o.actual));
  const CompareResult result = compare_outputs(expected, actual, options);
  const std::string tolerance = fmt::format(
      "rtol {}, atol {}{}", options.rtol, options.atol,
      options.use_error_estimates ? fmt::format(", error estimates x{}", kErrorEstimateFactor)
                                  : "");
  const std::string records = records_text(expected, result.cases_compared);
  if (result.match()) {
    fmt::print(stderr, "apogee compare: {} fields in {} match ({})\n", result.fields_compared,
               records, tolerance);
    return kExitSuccess;
  }
  std::string lines;
  for (const Difference& d : result.differences) {
    lines += format_difference(d);
    lines += '\n';
  }
  std::fputs(lines.c_str(), stdout);
  std::fflush(stdout);
  fmt::print(stderr,
             "apogee compare: {} difference{} between {} and {} ({} fields in {} compared; "
             "{})\n",
             result.differences.size(), result.differences.size() == 1 ? "" : "s",
             quoted_text(input_name(o.expected)), quoted_text(input_name(o.actual)),
             result.fields_compared, records, tolerance);
  return kExitDifferences;
}

}  // namespace

std::function<int()> setup_compare(CLI::App& app) {
  auto o = std::make_shared<CompareCliOptions>();
  app.add_option("expected", o->expected,
                 "The reference output (JSON, JSON Lines or CSV of apogee optimize, simulate, "
                 "curve, dispersion or size; told apart by content); - reads standard input")
      ->required()
      ->type_name("EXPECTED");
  app.add_option("actual", o->actual,
                 "The output to check, of the same kind and format; - reads standard input")
      ->required()
      ->type_name("ACTUAL");
  app.add_option("--rtol", o->compare.rtol,
                 "Relative tolerance: numbers a (expected) and b match when |a - b| <= atol + "
                 "rtol |a| (default 1e-9)")
      ->type_name("R")
      ->check(CLI::Validator(finite_non_negative, "R >= 0"));
  app.add_option("--atol", o->compare.atol, "Absolute tolerance (default 0)")
      ->type_name("A")
      ->check(CLI::Validator(finite_non_negative, "A >= 0"));
  app.add_option("--ignore", o->compare.ignore,
                 fmt::format("Do not compare KEY: dotted names that match a key where they "
                             "appear in it as consecutive components, anywhere (loads: every "
                             "strategy's loads; search.status; {}.apogee_m; t_s: every "
                             "series.t_s[i], t_s[3] only that one); repeatable or "
                             "comma-separated. meta.tool_version is always ignored",
                             strategy_id(Strategy::kConstantQ)))
      ->type_name("KEY")
      ->delimiter(',')
      ->allow_extra_args(false);
  app.add_option("--tol", o->tolerances,
                 "Relative tolerance R of the keys KEY matches (as for --ignore), instead of "
                 "--rtol; the most specific KEY wins (most components, then the last given): "
                 "--tol optimal=1e-4 --tol optimal.apogee_m=1e-7; repeatable or comma-separated")
      ->type_name("KEY=R")
      ->delimiter(',')
      ->allow_extra_args(false);
  app.add_flag("--no-error-estimates", o->no_estimates,
               "Compare every number at its tolerance alone: no field's error estimate widens "
               "it (by default X_error_estimate_U widens the tolerance of the X_U beside it to "
               "3 times the larger of the two files' estimates)");
  app.add_flag("--all-fields", o->all_fields,
               "Compare the solver's bookkeeping too (by default ignored: the fields the code "
               "flags as bookkeeping for the expected output's kind, e.g. evaluation counts, "
               "status words, NLopt codes, the conditions' residuals, the spec's path, the "
               "solver settings)");
  app.add_flag("--strict", o->strict,
               "Byte-level check: the two files must be identical (no tolerance, nothing "
               "ignored)");
  app.footer(
      fmt::format(
          "Numbers match within the tolerance; a number with an error estimate beside it "
          "(apogee_m and apogee_error_estimate_m) within max(atol + rtol |a|, 3 max(|e_expected|, "
          "|e_actual|)), and the two estimates within the apogee's own tolerance (atol + rtol "
          "|a|). Strings match when equal but for the numbers in them, and those within the "
          "field's tolerance (an error message quoting a value); booleans and null exactly. A "
          "missing or extra case or field is a difference; outputs of different kinds (optimize "
          "against simulate) or formats (CSV against JSON) are an input error (exit 2). Each "
          "difference is one line on standard output: `case 3  {}.apogee_m  expected "
          "35447.38  actual 35448.1  rel 2.0e-05`. Exit 0: match, 1: differences, 2: bad usage "
          "or input.\nIn CI, against a reference made by the same command line: `apogee compare "
          "expected.json actual.json --rtol 1e-2 --tol apogee_m=1e-6 --tol loads=1e-1` pins the "
          "apogees to 1e-6 (or 3 times their error estimate), the loads to 10 % and the rest to "
          "1 %: the decisions of the flat optima in real air, and the times of flat peaks, move "
          "with any change of the integrator's steps; a change of the rocket moves the apogees "
          "(docs/reference/compare.md).\n",
          strategy_id(Strategy::kConstantQ)) +
      app.get_footer());
  return [o] { return run_compare(*o); };
}

}  // namespace apogee::cli

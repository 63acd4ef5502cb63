// apogee compare: the regression check of one apogee output against another.

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  bool all_fields = false, strict = false;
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

std::string finite_non_negative(const std::string& text);

// --tol KEY=R into (KEY, R). @throw UsageError naming the option.
std::vector<std::pair<std::string, double>> parse_tolerances(const std::vector<std::string>& t) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& item : t) {
    const auto eq = item.rfind('=');
    const std::string key = eq == std::string::npos ? "" : item.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (key.empty() || !finite_non_negative(value).empty()) {
      throw UsageError(
          fmt::format("--tol {:.80}: expected KEY=R with R a finite number >= 0", item));
    }
    out.emplace_back(key, std::stod(value));
  }
  return out;
}

int run_compare(const CompareCliOptions& o) {
  if (o.expected == "-" && o.actual == "-")
    throw UsageError("only one of EXPECTED and ACTUAL can be standard input (-)");
  CompareOptions options = o.compare;
  options.field_rtol = parse_tolerances(o.tolerances);
  options.ignore_bookkeeping = !o.all_fields;
  const std::string expected_text = input_text(o.expected);
  const std::string actual_text = input_text(o.actual);
  if (o.strict)
    return compare_bytes(o, expected_text, actual_text);
  const OutputRecords expected = parse_output(expected_text, input_name(o.expected));
  const OutputRecords actual = parse_output(actual_text, input_name(o.actual));
  const CompareResult result = compare_outputs(expected, actual, options);
  const std::string tolerance = fmt::format("rtol {}, atol {}", o.compare.rtol, o.compare.atol);
  if (result.match()) {
    fmt::print(stderr, "apogee compare: {} fields in {} cases match ({})\n", result.fields_compared,
               result.cases_compared, tolerance);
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
             "apogee compare: {} difference{} between {} and {} ({} fields in {} cases compared; "
             "{})\n",
             result.differences.size(), result.differences.size() == 1 ? "" : "s",
             quoted_text(input_name(o.expected)), quoted_text(input_name(o.actual)),
             result.fields_compared, result.cases_compared, tolerance);
  return kExitDifferences;
}

std::string finite_non_negative(const std::string& text) {
  try {
    std::size_t used = 0;
    const double x = std::stod(text, &used);
    if (used == text.size() && std::isfinite(x) && x >= 0.0) {
      return {};
    }
  } catch (const std::exception&) {
  }
  return fmt::format("\"{}\" is not a finite number >= 0", text);
}

}  // namespace

std::function<int()> setup_compare(CLI::App& app) {
  auto o = std::make_shared<CompareCliOptions>();
  app.add_option("expected", o->expected,
                 "The reference output (JSON, JSON Lines or CSV of apogee optimize, simulate or "
                 "curve; told apart by content); - reads standard input")
      ->required()
      ->type_name("EXPECTED");
  app.add_option("actual", o->actual,
                 "The output to check, of the same format; - reads standard input")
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
                 fmt::format("Do not compare KEY: a full path ({}.search, matching what lies "
                             "below it) or a last component (evaluations); repeatable or "
                             "comma-separated. meta.tool_version is always ignored",
                             strategy_id(Strategy::kConstantQ)))
      ->type_name("KEY")
      ->delimiter(',')
      ->allow_extra_args(false);
  app.add_option("--tol", o->tolerances,
                 "Relative tolerance of some keys, KEY=R (KEY matched as for --ignore, the "
                 "longest match winning; e.g. optimal=1e-4 --tol optimal.apogee_m=1e-7); "
                 "repeatable or comma-separated")
      ->type_name("KEY=R")
      ->delimiter(',')
      ->allow_extra_args(false);
  app.add_flag("--all-fields", o->all_fields,
               "Compare the solver's bookkeeping too (by default ignored: the fields the "
               "expected output lists in meta.bookkeeping, e.g. evaluation counts, status words, "
               "NLopt codes, the spec's path, the solver settings)");
  app.add_flag("--strict", o->strict,
               "Byte-level check: the two files must be identical (no tolerance, nothing "
               "ignored)");
  app.footer(
      fmt::format("Strings and booleans must match exactly; a missing or extra case or field is "
                  "a difference. Each difference is one line on standard output: `case 3  "
                  "{}.apogee_m  expected 35447.38  actual 35448.1  rel 2.0e-05`.\n",
                  strategy_id(Strategy::kConstantQ)) +
      app.get_footer());
  return [o] { return run_compare(*o); };
}

}  // namespace apogee::cli

// What the subcommands of the CLI share (common.hpp): the spec, format and strategy options,
// loading the spec, and the log of the cases that failed.

#include "common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/numbers.hpp"
#include "apogee/io/json_writer.hpp"

namespace apogee::cli {

void add_spec_options(CLI::App& app, SpecOptions& o) {
  app.add_option("spec", o.path,
                 "Rocket spec (JSON, docs/reference/spec.md); - reads it from standard input; "
                 "default: the embedded paper case (Lee 2012, section 3.3, mass ratios 4, 6, 8)");
  app.add_option("--set", o.sets,
                 "Override a spec leaf: PATH=VALUE, PATH=FROM:TO:STEP or PATH=A,B,C "
                 "(e.g. vehicle.mass_ratio=2:10:0.5); PATH=null removes the key; repeatable")
      ->type_name("PATH=VALUE")
      ->allow_extra_args(false);
  app.add_option("--unset", o.unsets,
                 "Remove a key (a leaf, a section or description) from the spec before the --set "
                 "overrides, e.g. --unset vehicle.propellant_mass_kg --set vehicle.mass_ratio=4; "
                 "repeatable")
      ->type_name("PATH")
      ->allow_extra_args(false);
  app.add_option("--intervals", o.intervals,
                 fmt::format("Steps N of the implicit scheme, Eq. 17 (same as --set "
                             "solver.intervals=N; default {} as in the paper)",
                             SolverSettings{}.intervals))
      ->type_name("N");
  app.add_option("--optimal-method", o.optimal_method,
                 "How the optimal program is found (same as --set solver.optimal_method=M): "
                 "indirect (default: the necessary conditions, the direct method where they "
                 "fail), direct (the 12-segment direct method) or both (the direct method as a "
                 "check, optimal.direct_check)")
      ->check(CLI::IsMember({"indirect", "direct", "both"}))
      ->type_name("METHOD");
}

Spec load_spec(const SpecOptions& o) {
  std::vector<std::string> sets = o.sets;
  if (o.intervals) {
    sets.push_back(fmt::format("solver.intervals={}", *o.intervals));
  }
  if (!o.optimal_method.empty()) {
    sets.push_back("solver.optimal_method=" + o.optimal_method);
  }
  Spec spec = o.path.empty() ? Spec::paper_default(sets, o.unsets)
                             : Spec::from_file(o.path, sets, o.unsets);
  for (const std::string& note : spec.notes())
    fmt::print(stderr, "apogee: note: {}\n", note);
  return spec;
}

void check_motor_strategy(const Spec& spec, bool requested) {
  if (requested && !spec.has_motor()) {
    throw UsageError(fmt::format(
        "--strategy {} needs a motor: give \"engine.thrust_curve\" (a .eng or .csv file) in "
        "the spec",
        info(Strategy::kThrustCurve).cli_name));
  }
}

namespace {

const char* format_name(Format f) {
  switch (f) {
    case Format::kJson:
      return "json";
    case Format::kCsv:
      return "csv";
    case Format::kJsonl:
      return "jsonl";
    case Format::kTable:
      break;
  }
  return "table";
}

}  // namespace

Format FormatChoice::resolve(const std::string& output_path) const {
  if (given)
    return *given;
  return output_path.empty() && ::isatty(STDOUT_FILENO) ? Format::kTable : machine;
}

void add_format_option(CLI::App& app, FormatChoice& format, const std::vector<Format>& allowed) {
  std::map<std::string, Format> names;
  std::string listed;
  for (const Format f : allowed) {
    names[format_name(f)] = f;
    listed += listed.empty() ? "" : ", ";
    listed += format_name(f);
  }
  app.add_option("--format", format.given,
                 fmt::format("Output format: {} (default: table on a terminal, {} otherwise: "
                             "in pipes, files and scripts)",
                             listed, format_name(format.machine)))
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case))
      ->type_name("FORMAT");
}

// A strategy name as the CLI spells it (constant-q) or as outputs do (constant_q), any case,
// into the enum's number for CLI11; anything else is refused naming the valid names.
CLI::Validator strategy_names(const std::vector<Strategy>& allowed) {
  const std::string listed = cli_names(allowed, "or");
  return CLI::Validator(
      [allowed, listed](std::string& input) {
        if (input.empty())
          return fmt::format("an empty strategy name (valid: {})", listed);
        const std::optional<Strategy> s = strategy_named(input);
        if (!s || std::find(allowed.begin(), allowed.end(), *s) == allowed.end())
          return fmt::format("\"{:.40}\" is not a strategy here (valid: {})", input, listed);
        input = std::to_string(static_cast<int>(*s));
        return std::string();
      },
      "");
}

void add_strategy_option(CLI::App& app, Strategy& strategy, const std::vector<Strategy>& allowed,
                         const std::string& help) {
  app.add_option("--strategy", strategy,
                 fmt::format("{}; one of {} (default {})", help, cli_names(allowed, "or"),
                             info(strategy).cli_name))
      ->transform(strategy_names(allowed))
      ->type_name("STRATEGY");
}

void add_strategies_option(CLI::App& app, std::vector<Strategy>& strategies,
                           const std::vector<Strategy>& allowed, const std::string& help) {
  // Split by hand: CLI11's delimiter drops empty elements, and "constant-q," is a typo to name.
  const CLI::Validator name = strategy_names(allowed);
  app.add_option_function<std::vector<std::string>>(
         "--strategy",
         [&strategies, name](const std::vector<std::string>& lists) {
           for (const std::string& list : lists) {
             std::size_t start = 0;
             for (std::size_t end = 0; end != std::string::npos; start = end + 1) {
               end = list.find(',', start);
               std::string element =
                   list.substr(start, end == std::string::npos ? end : end - start);
               if (const std::string problem = name(element); !problem.empty())
                 throw CLI::ValidationError("--strategy", problem);
               const auto s = static_cast<Strategy>(std::stoi(element));
               if (std::find(strategies.begin(), strategies.end(), s) == strategies.end())
                 strategies.push_back(s);
             }
           }
         },
         fmt::format("{}: a comma list of {} (default: all)", help, cli_names(allowed)))
      ->type_name("LIST");
}

void FailureLog::add(std::size_t index, const std::string& what, const std::string& message) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++count_;
  cases_.insert(index);
  if (!first_ || index < first_->index)
    first_ = First{index, what, message};
}

void FailureLog::add_failed_strategies(std::size_t index, const CaseResult& r) {
  for (const StrategyOutcome* o : r.computed()) {
    if (o->status() == StrategyStatus::kFailed)
      add(index, info(o->strategy).cli_name, o->error());
  }
}

std::string FailureLog::record_current(std::size_t index, bool fail_fast) {
  if (fail_fast)
    rethrow_for_case(index);
  std::string message = case_failure_message();
  add(index, "", message);
  return message;
}

int FailureLog::exit_code(std::size_t cases) const {
  if (!count_)
    return kExitSuccess;
  std::fprintf(stderr, "apogee: %s\n", summary(cases).c_str());
  return kExitCasesFailed;
}

std::string FailureLog::summary(std::size_t cases) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::string where = first_->what.empty()
                                ? fmt::format("case {}", first_->index)
                                : fmt::format("case {}, {}", first_->index, first_->what);
  return fmt::format(
      "{} of {} cases failed{} (first: {}: {:.300}); each failure is in the output in its "
      "place with \"status\": \"failed\"",
      cases_.size(), cases,
      count_ > cases_.size() ? fmt::format(", {} failures in all", count_) : std::string(), where,
      first_->message);
}

namespace {
double parse_number(const std::string& s, const std::string& option, const std::string& text) {
  if (const auto x = parse_decimal(s))
    return *x;
  throw UsageError(fmt::format("{} {:.100}: \"{:.40}\" is not a finite number", option, text, s));
}
}  // namespace

std::pair<double, double> parse_bounds(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos) {
    throw UsageError(fmt::format("{} {}: bounds are written LOW:HIGH", option, text));
  }
  const double lo = parse_number(text.substr(0, colon), option, text);
  const double hi = parse_number(text.substr(colon + 1), option, text);
  if (!(lo > 0.0 && hi > lo)) {
    throw UsageError(fmt::format("{} {}: bounds need 0 < LOW < HIGH", option, text));
  }
  return {lo, hi};
}

std::vector<double> parse_range(const std::string& text, const std::string& option) {
  const auto a = text.find(':');
  const auto b = a == std::string::npos ? a : text.find(':', a + 1);
  if (b == std::string::npos) {
    throw UsageError(fmt::format("{} {}: a range is written FROM:TO:STEP", option, text));
  }
  const double from = parse_number(text.substr(0, a), option, text);
  const double to = parse_number(text.substr(a + 1, b - a - 1), option, text);
  const double step = parse_number(text.substr(b + 1), option, text);
  if (range_problem(from, to, step)) {
    throw UsageError(fmt::format("{} {}: a range needs STEP > 0, TO >= FROM and at most {} values",
                                 option, text, kMaxValuesPerLeaf));
  }
  return expand_range(from, to, step);  // the spec's ranges' expander
}

CLI::Validator positive_number() {
  return CLI::Validator(
      [](const std::string& text) {
        const auto x = parse_decimal(text);
        return x && *x > 0.0 ? std::string()
                             : fmt::format("\"{}\" is not a finite number > 0", quoted_text(text));
      },
      "POSITIVE");
}

void add_output_option(CLI::App& app, std::string& output, const std::string& what) {
  app.add_option("-o,--output", output,
                 fmt::format("Write {} to FILE (atomically: a temporary file renamed on "
                             "success, nothing on failure) instead of standard output",
                             what))
      ->type_name("FILE")
      ->check(CLI::Validator(
          [](const std::string& name) {
            return name.empty() ? std::string("an empty file name (omit -o for standard output)")
                                : std::string();
          },
          ""));
}

void check_distinct_outputs(const std::string& a, const char* a_name, const std::string& b,
                            const char* b_name) {
  if (a.empty() || b.empty())
    return;
  std::error_code error;
  const auto path_a = std::filesystem::weakly_canonical(std::filesystem::absolute(a, error), error);
  const auto path_b = std::filesystem::weakly_canonical(std::filesystem::absolute(b, error), error);
  if (path_a == path_b ||
      (std::filesystem::exists(a, error) && std::filesystem::equivalent(a, b, error)))
    throw UsageError(
        fmt::format("{} and {} name the same file ({:.200}): one would overwrite "
                    "the other",
                    a_name, b_name, a));
}

void add_fail_fast_option(CLI::App& app, bool& fail_fast) {
  app.add_flag("--fail-fast", fail_fast,
               "Stop at the first case or strategy that fails (exit 3, nothing written) instead "
               "of writing it in its place marked \"status\": \"failed\" and exiting 4 at the "
               "end");
}

void add_max_cases_option(CLI::App& app, std::size_t& max_cases) {
  app.add_option(
         "--max-cases", max_cases,
         fmt::format("Refuse sweeps with more cases than this (default {})", kDefaultMaxCases))
      ->check(CLI::Range(std::size_t{1}, std::numeric_limits<std::size_t>::max() / 2))
      ->type_name("N");
}

void check_case_count(const Spec& spec, std::size_t max_cases) {
  const std::size_t n = spec.case_count();
  if (n > max_cases) {
    throw UsageError(fmt::format(
        "the sweep has {} cases, more than the limit of {}; raise it with --max-cases {} if you "
        "mean it",
        n == std::numeric_limits<std::size_t>::max() ? std::string("more than 1.8e19")
                                                     : std::to_string(n),
        max_cases, n));
  }
}

std::string indented(const std::string& text, int spaces) {
  std::string out;
  for (char ch : text) {
    out += ch;
    if (ch == '\n')
      out.append(static_cast<std::size_t>(spaces), ' ');
  }
  return out;
}

JsonCasesWriter::JsonCasesWriter(OutputSink& out, const nlohmann::ordered_json& meta) : out_(out) {
  out_.write("{\n  \"meta\": " + indented(to_json_text(meta), 2) + ",\n  \"cases\": [");
}

void JsonCasesWriter::add(const nlohmann::ordered_json& one_case) {
  out_.write((count_++ == 0 ? "\n    " : ",\n    ") + indented(to_json_text(one_case), 4));
}

void JsonCasesWriter::finish() {
  out_.write(count_ ? "\n  ]\n}\n" : "]\n}\n");
}

std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  std::size_t k = 0, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || !in.eof() || n == 0 || k == 0 || k > n) {
    throw UsageError(fmt::format("--shard {}: expected K/N with 1 <= K <= N", text));
  }
  return {k, n};
}

}  // namespace apogee::cli

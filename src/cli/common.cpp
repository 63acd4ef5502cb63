#include "common.hpp"

#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/io/json_writer.hpp"

namespace apogee::cli {

void add_spec_options(CLI::App& app, SpecOptions& o) {
  app.add_option("spec", o.path,
                 "Rocket spec (JSON, README \"The rocket spec\"); - reads it from standard input; "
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
    throw UsageError(
        "--strategy thrust-curve needs a motor: give \"engine.thrust_curve\" (a .eng or .csv "
        "file) in the spec");
  }
}

void add_format_option(CLI::App& app, Format& format, bool allow_jsonl) {
  std::map<std::string, Format> names{{"json", Format::kJson}, {"csv", Format::kCsv}};
  if (allow_jsonl) {
    names["jsonl"] = Format::kJsonl;
  }
  std::string listed;
  for (const auto& [name, value] : names) {
    listed += listed.empty() ? "" : ", ";
    listed += name + (value == format ? " (default)" : "");
  }
  app.add_option("--format", format, fmt::format("Output format: {}", listed))
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case))
      ->type_name("FORMAT");
}

// A strategy name as the CLI spells it (constant-q) or as outputs do (constant_q), any case,
// into the enum's number for CLI11; anything else is refused naming the valid names.
CLI::Validator strategy_names(const std::map<std::string, Strategy>& names) {
  std::string listed;
  for (const auto& [name, value] : names)
    listed += (listed.empty() ? "" : ", ") + name;
  return CLI::Validator(
      [names, listed](std::string& input) {
        std::string key = input;
        for (char& ch : key)
          ch = ch == '_' ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        const auto found = names.find(key);
        if (found == names.end())
          return fmt::format("\"{:.40}\" is not a strategy (valid: {})", input, listed);
        input = std::to_string(static_cast<int>(found->second));
        return std::string();
      },
      "");
}

void add_strategy_option(CLI::App& app, Strategy& strategy, bool allow_optimal) {
  std::map<std::string, Strategy> names{{"constant-q", Strategy::kConstantQ},
                                        {"constant-mdot", Strategy::kConstantMdot}};
  std::string help = "constant-q (default; Eq. 30 for curve) or constant-mdot (Eq. 31)";
  if (allow_optimal) {
    names["optimal"] = Strategy::kOptimal;
    names["thrust-curve"] = Strategy::kThrustCurve;
    help =
        "constant-q (default), constant-mdot, optimal (the Goddard program) or thrust-curve (the "
        "motor of engine.thrust_curve)";
  }
  app.add_option("--strategy", strategy, help)
      ->transform(strategy_names(names))
      ->type_name("STRATEGY");
}

void add_strategies_option(CLI::App& app, std::vector<Strategy>& strategies) {
  const std::map<std::string, Strategy> names{{"constant-q", Strategy::kConstantQ},
                                              {"constant-mdot", Strategy::kConstantMdot},
                                              {"optimal", Strategy::kOptimal},
                                              {"thrust-curve", Strategy::kThrustCurve}};
  app.add_option("--strategy", strategies,
                 "Strategies to compute, a comma list of constant-q, constant-mdot, optimal and "
                 "thrust-curve (default: all; thrust-curve when the spec gives a motor); the "
                 "output holds only those")
      ->delimiter(',')
      ->transform(strategy_names(names))
      ->type_name("LIST");
}

namespace {
double parse_number(const std::string& s, const std::string& option, const std::string& text) {
  try {
    std::size_t used = 0;
    const double x = std::stod(s, &used);
    if (used == s.size() && std::isfinite(x)) {
      return x;
    }
  } catch (const std::exception&) {
  }
  throw UsageError(fmt::format("{} {}: \"{}\" is not a finite number", option, text, s));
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

void add_fail_fast_option(CLI::App& app, bool& fail_fast) {
  app.add_flag("--fail-fast", fail_fast,
               "Stop at the first case that fails (exit 3, nothing written) instead of writing "
               "it marked \"status\": \"failed\" and exiting 4 at the end");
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

#pragma once
// Options and helpers shared by the subcommands of the apogee CLI.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apogee/case/case_solver.hpp"
#include "apogee/io/spec.hpp"

namespace apogee::cli {

//! Where the cases come from: a spec file (or the embedded paper spec) and --set overrides.
struct SpecOptions {
  std::string path;                 //!< empty: the embedded paper spec
  std::vector<std::string> sets;    //!< --set PATH=VALUE
  std::vector<std::string> unsets;  //!< --unset PATH, applied before the --set overrides
  std::optional<int> intervals;     //!< --intervals N, shorthand for --set solver.intervals=N
  std::string optimal_method;       //!< --optimal-method M: --set solver.optimal_method=M
};

void add_spec_options(CLI::App& app, SpecOptions& options);
Spec load_spec(const SpecOptions& options);

enum class Format { kJson, kCsv, kJsonl };
//! --format: json, csv and, with allow_jsonl, jsonl; `format` holds the default.
void add_format_option(CLI::App& app, Format& format, bool allow_jsonl);
//! --strategy: constant-q (the default) or constant-mdot, and optimal with allow_optimal.
void add_strategy_option(CLI::App& app, Strategy& strategy, bool allow_optimal);
//! --strategy for `optimize`: a comma list of strategies; empty: all.
void add_strategies_option(CLI::App& app, std::vector<Strategy>& strategies);

//! Parses "LO:HI" (two numbers). @throw UsageError naming `option`.
std::pair<double, double> parse_bounds(const std::string& text, const std::string& option);
//! Parses "FROM:TO:STEP" into its values. @throw UsageError naming `option`.
std::vector<double> parse_range(const std::string& text, const std::string& option);

}  // namespace apogee::cli

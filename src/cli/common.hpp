#pragma once
// Options and helpers shared by the subcommands of the apogee CLI.

#include <cstdio>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apogee/case/case_solver.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/atomic_file.hpp"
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
//! @throw UsageError when the thrust_curve strategy is `requested` but the spec has no motor.
void check_motor_strategy(const Spec& spec, bool requested);

enum class Format { kJson, kCsv, kJsonl, kTable };
//! The output format of a subcommand: --format as given, or the default: the plain-text table
//! when standard output is a terminal (and no -o), `machine` (JSON or CSV) otherwise, so that
//! scripts and pipes always see the machine format.
struct FormatChoice {
  std::optional<Format> given;
  Format machine = Format::kJson;
  Format resolve(const std::string& output_path) const;
};
//! --format among `allowed` (json, csv, jsonl, table), with the default stated in the help.
void add_format_option(CLI::App& app, FormatChoice& format, const std::vector<Format>& allowed);

//! --strategy: one strategy among `allowed` (registry names), `strategy` holding the default.
void add_strategy_option(CLI::App& app, Strategy& strategy, const std::vector<Strategy>& allowed,
                         const std::string& help);
//! The validator of a finite number > 0 in decimal notation (CLI::PositiveNumber's message
//! prints DBL_MAX in 300 digits): "\"0\" is not a finite number > 0".
CLI::Validator positive_number();
//! The validator of strategy names (constant-q or constant_q, any case) among `allowed`.
CLI::Validator strategy_names(const std::vector<Strategy>& allowed);
//! --strategy LIST: a comma list of strategies among `allowed`; empty: all of them.
void add_strategies_option(CLI::App& app, std::vector<Strategy>& strategies,
                           const std::vector<Strategy>& allowed, const std::string& help);

//! Parses "LO:HI" (two numbers). @throw UsageError naming `option`.
std::pair<double, double> parse_bounds(const std::string& text, const std::string& option);

//! The failures of a run (whole cases, or single strategies of a case), filled from the worker
//! threads.
class FailureLog {
 public:
  //! Case `index` failed; `what` names the strategy ("" for the whole case).
  void add(std::size_t index, const std::string& what, const std::string& message);
  //! The strategies of a case's result that failed.
  void add_failed_strategies(std::size_t index, const CaseResult& r);
  std::size_t count() const { return count_; }
  //! Inside a catch block for case `index`: with `fail_fast`, rethrows it as the case's failure
  //! (rethrow_for_case, exit 3); otherwise records its message (case_failure_message) and
  //! returns it, for the case's place in the output.
  std::string record_current(std::size_t index, bool fail_fast);
  //! The run's exit code: kExitCasesFailed, with the summary on stderr, when anything failed.
  int exit_code(std::size_t cases) const;
  //! "N of M cases failed (first: case I, constant-q: message)".
  std::string summary(std::size_t cases) const;

 private:
  mutable std::mutex mutex_;
  std::size_t count_ = 0;
  std::set<std::size_t> cases_;  // the cases with a failure
  struct First {
    std::size_t index;
    std::string what, message;
  };
  std::optional<First> first_;
};

//! -o,--output FILE into `output` (a file name: "" is refused), written atomically; `what` says
//! what the file holds.
void add_output_option(CLI::App& app, std::string& output, const std::string& what);
//! @throw UsageError when two output options name the same file (one would overwrite the
//! other): `a` of option `a_name` and `b` of `b_name`, either empty for not given.
void check_distinct_outputs(const std::string& a, const char* a_name, const std::string& b,
                            const char* b_name);

//! --fail-fast into `fail_fast`.
void add_fail_fast_option(CLI::App& app, bool& fail_fast);

//! Default of --max-cases: sweeps with more cases are refused unless raised.
inline constexpr std::size_t kDefaultMaxCases = 1'000'000;
//! --max-cases N (a positive count) into `max_cases`.
void add_max_cases_option(CLI::App& app, std::size_t& max_cases);
//! @throw UsageError when the spec has more than `max_cases` cases.
void check_case_count(const Spec& spec, std::size_t max_cases);

//! `text` with `spaces` more spaces after every line break (a JSON block nested one level).
std::string indented(const std::string& text, int spaces);

//! A JSON document {"meta": ..., "cases": [...]} written case by case, so that a sweep never
//! holds more than one case's JSON: the same bytes as to_json_text of the whole document.
class JsonCasesWriter {
 public:
  JsonCasesWriter(OutputSink& out, const nlohmann::ordered_json& meta);
  void add(const nlohmann::ordered_json& one_case);
  //! The closing brackets (before out.commit()).
  void finish();

 private:
  OutputSink& out_;
  std::size_t count_ = 0;
};
//! Parses --shard "K/N" (1 <= K <= N). @throw UsageError.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text);
//! Parses "FROM:TO:STEP" into its values. @throw UsageError naming `option`.
std::vector<double> parse_range(const std::string& text, const std::string& option);

}  // namespace apogee::cli

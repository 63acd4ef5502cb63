#pragma once
// Options and helpers shared by the subcommands of the apogee CLI.

#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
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

enum class Format { kJson, kCsv, kJsonl };
//! --format: json, csv and, with allow_jsonl, jsonl; `format` holds the default.
void add_format_option(CLI::App& app, Format& format, bool allow_jsonl);
//! --strategy: constant-q (the default) or constant-mdot, and optimal with allow_optimal.
void add_strategy_option(CLI::App& app, Strategy& strategy, bool allow_optimal);
//! The validator of strategy names (constant-q or constant_q, any case) among `names`.
CLI::Validator strategy_names(const std::map<std::string, Strategy>& names);
//! --strategy for `optimize`: a comma list of strategies; empty: all.
void add_strategies_option(CLI::App& app, std::vector<Strategy>& strategies);

//! Parses "LO:HI" (two numbers). @throw UsageError naming `option`.
std::pair<double, double> parse_bounds(const std::string& text, const std::string& option);

//! The failed cases of a sweep, filled from the worker threads.
class FailureLog {
 public:
  void add(std::size_t index, const std::string& message) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    if (!first_ || index < first_->first)
      first_ = {index, message};
  }
  std::size_t count() const { return count_; }
  //! Inside a catch block for case `index`: with `fail_fast`, rethrows it as the case's failure
  //! (rethrow_for_case, exit 3); otherwise records its message (case_failure_message) and
  //! returns it, for the case's place in the output.
  std::string record_current(std::size_t index, bool fail_fast) {
    if (fail_fast)
      rethrow_for_case(index);
    std::string message = case_failure_message();
    add(index, message);
    return message;
  }
  //! The run's exit code: kExitCasesFailed, with the summary on stderr, when a case failed.
  int exit_code(std::size_t cases) const {
    if (!count_)
      return kExitSuccess;
    std::fprintf(stderr, "apogee: %s\n", summary(cases).c_str());
    return kExitCasesFailed;
  }
  //! "N of M cases failed (first: case I: message)".
  std::string summary(std::size_t cases) const {
    return fmt::format(
        "{} of {} cases failed (first: case {}: {}); each is in the output with "
        "\"status\": \"failed\"",
        count_, cases, first_->first, first_->second);
  }

 private:
  std::mutex mutex_;
  std::size_t count_ = 0;
  std::optional<std::pair<std::size_t, std::string>> first_;
};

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

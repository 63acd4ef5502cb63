// apogee optimize: the optimum of both strategies for every case of a spec.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "apogee/case/flight_limits.hpp"
#include "apogee/case/general_optimum.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/atomic_file.hpp"
#include "apogee/io/json_writer.hpp"
#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"
#include "apogee/io/sweep.hpp"
#include "common.hpp"
#include "subcommands.hpp"

namespace apogee::cli {
namespace {

struct OptimizeOptions {
  SpecOptions spec;
  FormatChoice format{std::nullopt, Format::kJson};
  std::string output;
  std::string q_bounds, mass_flow_bounds;
  unsigned threads = 0;  // 0: all cores
  std::string shard;     // K/N
  std::size_t max_cases = kDefaultMaxCases;
  bool quiet = false, progress = false;
  std::vector<Strategy> strategies;  // empty: all
  bool fail_fast = false;
};

SearchBounds bounds_from(const OptimizeOptions& o) {
  SearchBounds b;
  if (!o.q_bounds.empty()) {
    std::tie(b.q_lo, b.q_hi) = parse_bounds(o.q_bounds, "--q-bounds");
  }
  if (!o.mass_flow_bounds.empty()) {
    std::tie(b.mass_flow_lo, b.mass_flow_hi) =
        parse_bounds(o.mass_flow_bounds, "--mass-flow-bounds");
  }
  return b;
}

// A progress bar on stderr: rate and ETA, redrawn at most 5 times a second. It counts cases as
// the workers finish them, so a slow sweep shows progress case by case; it appears once the run
// has taken kProgressAfter (on a terminal), or at once when forced (--progress).
constexpr std::chrono::seconds kProgressAfter{2};
class ProgressBar {
 public:
  ProgressBar(bool enabled, bool forced, std::size_t total)
      : enabled_(enabled), forced_(forced), total_(total), start_(Clock::now()) {}
  //! One more case done (thread-safe).
  void tick() {
    if (!enabled_)
      return;
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    const auto now = Clock::now();
    if (!(forced_ || now - start_ >= kProgressAfter) ||
        now - last_ < std::chrono::milliseconds(200))
      return;
    last_ = now;
    draw(now);
  }
  //! Ends the bar's line, if one was drawn.
  void finish() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (enabled_ && (drawn_ || forced_)) {
      draw(Clock::now());
      std::fprintf(stderr, "\n");
    }
  }

 private:
  using Clock = std::chrono::steady_clock;
  void draw(Clock::time_point now) {
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const auto d = static_cast<double>(done_);
    const double rate = elapsed > 0 ? d / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * done_ / total_) : width;
    std::fprintf(stderr, "\r[%s%s] %5.1f%% %zu/%zu cases  %.1f cases/s  ETA %.0f s ",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                 total_ ? 100.0 * d / static_cast<double>(total_) : 100.0, done_, total_, rate,
                 eta);
  }
  bool enabled_, forced_;
  std::size_t total_, done_ = 0;
  bool drawn_ = false;
  Clock::time_point start_, last_;
  std::mutex mutex_;
};

// The text before the cases: the CSV header or the JSONL meta line, only in the first shard
// (`cat` of the shards in order is then byte for byte the unsharded output), or the opening of
// the JSON document with its meta block.
void write_head(OutputSink& out, const Spec& spec, Format format, bool first_shard) {
  if (format == Format::kCsv && first_shard) {
    out.write(optimum_csv_header(spec));
  } else if (format == Format::kJsonl && first_shard) {
    nlohmann::ordered_json meta;
    meta["meta"] = meta_json(spec, kOptimizeSchema);
    out.write(to_json_text(meta, -1) + "\n");
  } else if (format == Format::kJson) {
    out.write("{\n  \"meta\": " + indented(to_json_text(meta_json(spec, kOptimizeSchema)), 2) +
              ",\n  \"cases\": [");
  }
}

// What one run asks of each case.
struct CaseRequest {
  const Spec& spec;
  SearchBounds bounds;
  StrategySet selection;
  Format format = Format::kJson;
  bool fail_fast = false;
};

// A case's result, or why it failed as a whole.
struct CaseOutcome {
  std::optional<CaseResult> result;
  std::string error;
};

// One case, solved: a strategy that fails is in its place (the failure recorded), unless the
// run fails fast; a case that fails before its strategies is recorded as a whole.
CaseOutcome solve(const CaseRequest& q, const Case& c, FailureLog& failures,
                  std::atomic<std::size_t>& impulse_like_programs) {
  try {
    CaseOutcome out{solve_case(c.spec, q.bounds, q.selection, q.fail_fast), {}};
    const bool json = q.format == Format::kJson || q.format == Format::kJsonl;
    if (fail_non_finite(*out.result, json) && q.fail_fast) {
      for (const StrategyOutcome* s : out.result->computed()) {
        if (s->status() == StrategyStatus::kFailed)
          throw PhysicsError(s->error());
      }
    }
    failures.add_failed_strategies(c.index, *out.result);
    if (const OptimalProgram* o = out.result->optimal(); o && impulse_like(o->loads))
      ++impulse_like_programs;
    return out;
  } catch (...) {
    return {std::nullopt, failures.record_current(c.index, q.fail_fast)};
  }
}

// One case as text in the output's format (JSON: indented inside the cases array).
std::string case_text(const CaseRequest& q, const Case& c, const CaseOutcome& r) {
  if (q.format == Format::kCsv)
    return r.result ? optimum_csv_rows(c, *r.result)
                    : failed_case_csv_rows(c, q.selection, r.error);
  const nlohmann::ordered_json j =
      r.result ? optimum_json(c, *r.result) : failed_case_json(c, r.error);
  if (q.format == Format::kJsonl)
    return to_json_text(j, -1) + "\n";
  return (c.index == 0 ? "\n    " : ",\n    ") + indented(to_json_text(j), 4);
}

// The CSV has no room for the JSON's "warning": a note on stderr, for every format.
void note_impulse_like(std::size_t programs, std::size_t cases) {
  if (programs == 0)
    return;
  fmt::print(stderr,
             "apogee: note: the optimal program of {} of {} case(s) is impulse-like (an impulse, a "
             "peak above {} g or a phase under {} s): a mathematical optimum, not a flyable burn "
             "(\"flyable\": false); bound it with engine.max_thrust_to_weight\n",
             programs, cases, kImpulseLikeAcceleration_g, kImpulseLikePhase_s);
}

// The plain-text table of the whole run (it needs every row for its widths): the cases are
// solved on the workers, kept, and laid out in case order.
void write_table(OutputSink& out, const CaseRequest& q, const Shard& shard,
                 const SweepSettings& settings,
                 const std::function<CaseOutcome(const Case&)>& one) {
  std::vector<std::pair<Case, CaseOutcome>> done(shard.last - shard.first);
  run_sweep(
      shard, settings,
      [&](std::size_t i) {
        Case c = q.spec.at(i);
        CaseOutcome r = one(c);
        done[i - shard.first] = {std::move(c), std::move(r)};
        return std::string();
      },
      [](const std::string&) {});
  OptimizeTable table(q.spec);
  for (const auto& [c, r] : done) {
    if (r.result)
      table.add(c, *r.result);
    else
      table.add_failed(c, q.selection, r.error);
  }
  out.write(table.text());
}

int run_optimize(const OptimizeOptions& o) {
  const SearchBounds bounds = bounds_from(o);
  const Format format = o.format.resolve(o.output);
  std::size_t shard_k = 1, shard_n = 1;
  if (!o.shard.empty()) {
    std::tie(shard_k, shard_n) = parse_shard(o.shard);
    if (format == Format::kJson || format == Format::kTable) {
      throw UsageError(
          "--shard needs --format jsonl or csv (shards of those concatenate to the "
          "unsharded file; JSON documents and tables do not)");
    }
  }
  const Spec spec = load_spec(o.spec);
  check_motor_strategy(spec, std::find(o.strategies.begin(), o.strategies.end(),
                                       Strategy::kThrustCurve) != o.strategies.end());
  const std::size_t n = spec.case_count();
  check_case_count(spec, o.max_cases);
  const Shard shard = shard_of(n, shard_k, shard_n);
  OutputSink out(o.output);
  const CaseRequest request{spec, bounds, StrategySet::of(o.strategies), format, o.fail_fast};
  FailureLog failures;
  ProgressBar bar(!o.quiet && (o.progress || ::isatty(STDERR_FILENO)), o.progress,
                  shard.last - shard.first);
  std::atomic<std::size_t> impulse_like_programs{0};
  auto one = [&](const Case& c) {
    CaseOutcome r = solve(request, c, failures, impulse_like_programs);
    bar.tick();
    return r;
  };
  SweepSettings settings;
  settings.threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  if (format == Format::kTable) {
    write_table(out, request, shard, settings, one);
  } else {
    write_head(out, spec, format, shard_k == 1);
    run_sweep(
        shard, settings,
        [&](std::size_t i) {
          const Case c = spec.at(i);
          return case_text(request, c, one(c));
        },
        [&out](const std::string& text) { out.write(text); });
    if (format == Format::kJson)
      out.write(n ? "\n  ]\n}\n" : "]\n}\n");
  }
  bar.finish();
  out.commit();
  note_impulse_like(impulse_like_programs, shard.last - shard.first);
  return failures.exit_code(shard.last - shard.first);
}

}  // namespace

std::function<int()> setup_optimize(CLI::App& app) {
  auto o = std::make_shared<OptimizeOptions>();
  add_spec_options(app, o->spec);
  add_format_option(app, o->format, {Format::kJson, Format::kJsonl, Format::kCsv, Format::kTable});
  add_output_option(app, o->output, "the cases");
  app.add_option("--q-bounds", o->q_bounds,
                 fmt::format("Search bounds of q for constant q, LOW:HIGH in m/s (default: {} to "
                             "{} times v_j ln r, v_j and g at launch)",
                             kQLowerBound, kQUpperBound))
      ->type_name("LO:HI");
  app.add_option(
         "--mass-flow-bounds", o->mass_flow_bounds,
         fmt::format("Search bounds of the constant mass flow, LOW:HIGH in kg/s (default: the "
                     "paper's model from (1 + {}) lift-off flows m_o g / v_j to the larger of "
                     "{} lift-off flows and the flow whose Eq. 13 burnout velocity is 2 v_j ln r; "
                     "other models {} to {} lift-off flows)",
                     kMassFlowLowerMargin, kMassFlowUpperFactor, kGeneralMassFlowLower,
                     kGeneralMassFlowUpper))
      ->type_name("LO:HI");
  app.add_option("--threads", o->threads,
                 "Worker threads (default: all cores); the output does "
                 "not depend on it")
      ->check(CLI::Range(1u, 1024u))
      ->type_name("N");
  app.add_option("--shard", o->shard,
                 "Run only the K-th of N contiguous slices of the cases (jsonl/csv; the first "
                 "shard carries the header, so the shards concatenate to the whole run)")
      ->type_name("K/N");
  add_max_cases_option(app, o->max_cases);
  add_strategies_option(app, o->strategies, all_strategies(),
                        fmt::format("Strategies to compute (those that need a motor only where "
                                    "the spec gives one; the output holds only these)"));
  add_fail_fast_option(app, o->fail_fast);
  app.add_flag("--quiet", o->quiet, "No progress bar");
  app.add_flag("--progress", o->progress,
               fmt::format("Progress bar on stderr from the start, even when stderr is not a "
                           "terminal (default: on a terminal once a run has taken {} s)",
                           kProgressAfter.count()));
  return [o] { return run_optimize(*o); };
}

}  // namespace apogee::cli

// apogee optimize: the optimum of both strategies for every case of a spec.

#include <unistd.h>

#include <chrono>
#include <limits>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "apogee/atomic_file.hpp"
#include "apogee/error.hpp"
#include "apogee/json_writer.hpp"
#include "apogee/report.hpp"
#include "apogee/sweep.hpp"
#include "common.hpp"
#include "subcommands.hpp"

namespace apogee::cli {
namespace {

constexpr std::size_t kDefaultMaxCases = 1'000'000;

struct OptimizeOptions {
  SpecOptions spec;
  Format format = Format::kJson;
  std::string output;
  std::string q_bounds, mass_flow_bounds;
  unsigned threads = 0;  // 0: all cores
  std::string shard;     // K/N
  std::size_t max_cases = kDefaultMaxCases;
  bool quiet = false, progress = false;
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

std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  std::size_t k = 0, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || !in.eof() || n == 0 || k == 0 || k > n) {
    throw UsageError(fmt::format("--shard {}: expected K/N with 1 <= K <= N", text));
  }
  return {k, n};
}

// A progress bar on stderr: rate and ETA, redrawn at most 5 times a second.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), start_(Clock::now()), last_(start_) {}
  void update(std::size_t done, std::size_t total) {
    if (!enabled_)
      return;
    const auto now = Clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(200))
      return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const auto d = static_cast<double>(done);
    const auto t = static_cast<double>(total);
    const double rate = elapsed > 0 ? d / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
    const int width = 30;
    const int filled = total ? static_cast<int>(width * done / total) : width;
    std::fprintf(stderr, "\r[%s%s] %5.1f%% %zu/%zu cases  %.0f cases/s  ETA %.0f s ",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                 total ? 100.0 * d / t : 100.0, done, total, rate, eta);
    if (done == total)
      std::fprintf(stderr, "\n");
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  Clock::time_point start_, last_;
};

// `text` with `spaces` more spaces after every line break (a JSON block nested one level).
std::string indented(const std::string& text, int spaces) {
  std::string out;
  for (char ch : text) {
    out += ch;
    if (ch == '\n')
      out.append(static_cast<std::size_t>(spaces), ' ');
  }
  return out;
}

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

// One case as text in the output's format (JSON: indented inside the cases array).
std::string case_text(const Spec& spec, std::size_t i, const SearchBounds& bounds,
                      Format format) {
  const Case c = spec.at(i);
  CaseResult r;
  try {
    r = solve_case(c.spec, bounds);
  } catch (...) {
    rethrow_for_case(i);
  }
  switch (format) {
    case Format::kCsv:
      return optimum_csv_rows(c, r);
    case Format::kJsonl:
      return to_json_text(optimum_json(c, r), -1) + "\n";
    case Format::kJson:
      break;
  }
  return (i == 0 ? "\n    " : ",\n    ") + indented(to_json_text(optimum_json(c, r)), 4);
}

int run_optimize(const OptimizeOptions& o) {
  const SearchBounds bounds = bounds_from(o);
  std::size_t shard_k = 1, shard_n = 1;
  if (!o.shard.empty()) {
    std::tie(shard_k, shard_n) = parse_shard(o.shard);
    if (o.format == Format::kJson) {
      throw UsageError(
          "--shard needs --format jsonl or csv (shards of those concatenate to the "
          "unsharded file; JSON documents do not)");
    }
  }
  const Spec spec = load_spec(o.spec);
  const std::size_t n = spec.case_count();
  if (n > o.max_cases) {
    throw UsageError(fmt::format(
        "the sweep has {} cases, more than the limit of {}; raise it with --max-cases {} if you "
        "mean it",
        n == std::numeric_limits<std::size_t>::max() ? std::string("more than 1.8e19")
                                                     : std::to_string(n),
        o.max_cases, n));
  }
  const Shard shard = shard_of(n, shard_k, shard_n);
  OutputSink out(o.output);
  write_head(out, spec, o.format, shard_k == 1);
  const Format format = o.format;
  auto compute = [&](std::size_t i) { return case_text(spec, i, bounds, format); };
  SweepSettings settings;
  settings.threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  const bool show = !o.quiet && (o.progress || (::isatty(STDERR_FILENO) && n >= 2000));
  ProgressBar bar(show);
  settings.progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
  run_sweep(shard, settings, compute, [&out](const std::string& text) { out.write(text); });
  if (o.format == Format::kJson) {
    out.write(n ? "\n  ]\n}\n" : "]\n}\n");
  }
  out.commit();
  return kExitSuccess;
}

}  // namespace

std::function<int()> setup_optimize(CLI::App& app) {
  auto o = std::make_shared<OptimizeOptions>();
  add_spec_options(app, o->spec);
  add_format_option(app, o->format, true);
  app.add_option("-o,--output", o->output,
                 "Write to FILE (atomically: a temporary file renamed on success) instead of "
                 "standard output")
      ->type_name("FILE");
  app.add_option("--q-bounds", o->q_bounds,
                 "Search bounds of q for constant q, LOW:HIGH in m/s (default: 0.001 to 2 times "
                 "v_j ln r)")
      ->type_name("LO:HI");
  app.add_option("--mass-flow-bounds", o->mass_flow_bounds,
                 "Search bounds of the constant mass flow, LOW:HIGH in kg/s (default: just above "
                 "the lift-off flow m_o g / v_j to well past the impulsive limit)")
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
  app.add_option(
         "--max-cases", o->max_cases,
         fmt::format("Refuse sweeps with more cases than this (default {})", kDefaultMaxCases))
      ->type_name("N");
  app.add_flag("--quiet", o->quiet, "No progress bar");
  app.add_flag("--progress", o->progress,
               "Progress bar on stderr even when stderr is not a terminal");
  return [o] { return run_optimize(*o); };
}

}  // namespace apogee::cli

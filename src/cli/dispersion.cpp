// apogee dispersion: how sure the apogee is (README "Dispersion and sizing"): Monte Carlo over
// distributions of spec leaves, each strategy's burn fixed at its nominal optimum.

#include <algorithm>
#include <thread>

#include <fmt/format.h>

#include "apogee/case/dispersion.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/atomic_file.hpp"
#include "apogee/io/dispersion_output.hpp"
#include "apogee/io/json_writer.hpp"
#include "common.hpp"
#include "subcommands.hpp"

namespace apogee::cli {
namespace {

struct DispersionOptions {
  SpecOptions spec;
  std::vector<std::string> vary;
  std::size_t samples = 1000;
  std::uint64_t seed = 1;
  std::vector<Strategy> strategies;
  std::optional<double> robust;
  std::string shard;
  unsigned threads = 0;
  FormatChoice format{std::nullopt, Format::kJson};
  std::string output, samples_output;
};

int run_dispersion_command(const DispersionOptions& o) {
  const Spec spec = load_spec(o.spec);
  DispersionSettings settings;
  // The spec's distributions, then --vary (which replaces the spec's for the same leaf).
  for (const auto& [path, dist] : spec.dispersion())
    settings.vary.push_back({path, parse_distribution(dist)});
  for (const std::string& text : o.vary) {
    Variation v = parse_variation(text);
    const auto same = std::find_if(settings.vary.begin(), settings.vary.end(),
                                   [&](const Variation& w) { return w.path == v.path; });
    if (same != settings.vary.end())
      *same = std::move(v);
    else
      settings.vary.push_back(std::move(v));
  }
  if (settings.vary.empty()) {
    throw UsageError(
        "dispersion needs a distribution: --vary PATH=DISTRIBUTION or the spec's \"dispersion\" "
        "section");
  }
  settings.samples = o.samples;
  settings.seed = o.seed;
  settings.threads = o.threads
                         ? static_cast<int>(o.threads)
                         : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  settings.selection = StrategySet::of(o.strategies);
  if (!o.shard.empty()) {
    const auto [k, n] = parse_shard(o.shard);
    settings.first = (k - 1) * o.samples / n;
    settings.count = k * o.samples / n - settings.first;
  }
  check_motor_strategy(spec, std::find(o.strategies.begin(), o.strategies.end(),
                                       Strategy::kThrustCurve) != o.strategies.end());
  // The nominal case: each leaf at its distribution's mean (paths and rules checked here, once).
  CaseParameters nominal_values;
  for (const Variation& v : settings.vary)
    nominal_values.emplace_back(v.path, v.distribution.mean());
  const CaseSpec nominal = spec.sample(nominal_values, "dispersion --vary (the means)").spec;
  const SampleCase sample_case = [&spec](const CaseParameters& values) {
    return spec.sample(values, "dispersion --vary (a sample)").spec;
  };
  // Open the outputs before the run: a bad path fails at once, and nothing is written on failure.
  OutputSink out(o.output);
  std::optional<OutputSink> samples_out;
  if (!o.samples_output.empty())
    samples_out.emplace(o.samples_output);
  const DispersionResult r = run_dispersion(nominal, sample_case, settings);
  DispersionRun run{settings, {}};
  if (o.robust) {
    for (const StrategyDispersion& d : r.strategies) {
      if (robust_applies(d.strategy) && d.nominal_error.empty())
        run.robust.emplace_back(
            d.strategy, robust_burn(nominal, sample_case, r, d, *o.robust, settings.threads));
    }
  }
  const Format format = o.format.resolve(o.output);
  if (format == Format::kCsv)
    out.write(dispersion_csv(r));
  else if (format == Format::kTable)
    out.write(dispersion_table(r));
  else
    out.write(to_json_text(dispersion_json(spec, run, r)) + "\n");
  if (samples_out) {
    const bool csv = o.samples_output.size() > 4 &&
                     o.samples_output.compare(o.samples_output.size() - 4, 4, ".csv") == 0;
    const bool header = csv && settings.first == 0;
    std::string text = csv ? samples_csv(r) : samples_jsonl(r);
    if (csv && !header)
      text.erase(0, text.find('\n') + 1);  // the header only in the first shard
    samples_out->write(text);
    samples_out->commit();
  }
  out.commit();
  int code = kExitSuccess;
  for (const StrategyDispersion& d : r.strategies) {
    if (!d.nominal_error.empty()) {
      std::fprintf(stderr, "apogee: %s %.300s; the other strategies are computed\n",
                   info(d.strategy).cli_name, d.nominal_error.c_str());
      code = kExitCasesFailed;
    } else if (d.failed) {
      std::fprintf(stderr, "apogee: %s: %zu of %zu samples failed (first: %.300s)\n",
                   info(d.strategy).cli_name, d.failed, d.flights.size(),
                   d.first_failure.c_str());
      code = kExitCasesFailed;
    }
  }
  return code;
}

}  // namespace

std::function<int()> setup_dispersion(CLI::App& app) {
  auto o = std::make_shared<DispersionOptions>();
  add_spec_options(app, o->spec);
  app.add_option("--vary", o->vary,
                 "A spec leaf and its distribution, PATH=normal:MEAN:SD, PATH=uniform:LO:HI or "
                 "PATH=triangular:LO:MODE:HI (e.g. vehicle.drag_coefficient=normal:0.9:0.05); "
                 "repeatable, after the spec's \"dispersion\" section (replacing it for the same "
                 "leaf); the nominal case has each leaf at its mean")
      ->type_name("PATH=DIST");
  app.add_option("--samples", o->samples, fmt::format("Samples (default {})", o->samples))
      ->check(CLI::Range(std::size_t{2}, std::size_t{100'000'000}))
      ->type_name("N");
  app.add_option("--seed", o->seed,
                 fmt::format("Seed (default {}); sample i draws from (seed, i) alone, so the "
                             "samples do not depend on --threads or --shard",
                             o->seed))
      ->type_name("S");
  add_strategies_option(app, o->strategies, all_strategies(),
                        "Strategies (optimal: its nominal mass-flow schedule flown open loop; "
                        "thrust-curve: the motor as it is), those that apply");
  app.add_option("--robust", o->robust,
                 "Also find each simple strategy's decision that maximises this percentile of "
                 "the apogee over the same samples (e.g. 10), and its cost in nominal apogee")
      ->check(CLI::Range(0.0, 100.0))
      ->type_name("P");
  app.add_option("--shard", o->shard,
                 "Fly only the K-th of N contiguous slices of the samples; the statistics are "
                 "the slice's, and the slices' --samples-out files concatenate to the whole run's")
      ->type_name("K/N");
  app.add_option("--threads", o->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1u, 1024u))
      ->type_name("N");
  add_format_option(app, o->format, {Format::kJson, Format::kCsv, Format::kTable});
  app.add_option("-o,--output", o->output, "Write the summary to FILE atomically")
      ->type_name("FILE");
  app.add_option("--samples-out", o->samples_output,
                 "Write every sample (its values, each strategy's apogee and peak loads) to FILE: "
                 "CSV when FILE ends in .csv, else JSON Lines")
      ->type_name("FILE");
  return [o] { return run_dispersion_command(*o); };
}

}  // namespace apogee::cli

// apogee dispersion: how sure the apogee is (docs/reference/dispersion.md): Monte Carlo over
// distributions of spec leaves, each strategy's burn fixed at its nominal optimum.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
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
  std::string seed = "1";
  std::vector<Strategy> strategies;
  std::optional<double> robust;
  std::string shard;
  unsigned threads = 0;
  FormatChoice format{std::nullopt, Format::kJson};
  std::string output, samples_output;
};

// --seed: a whole number in [0, 2^64 - 1], nothing else (no sign, no saturation).
std::uint64_t seed_of(const std::string& text) {
  std::uint64_t seed = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, seed);
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw UsageError(fmt::format(
        "--seed {:.40}: a seed is a whole number from 0 to 18446744073709551615", text));
  }
  return seed;
}

// The distributions: the spec's "dispersion" section, then --vary (replacing the spec's for the
// same leaf; a leaf given twice to --vary is refused). `nominal` reads the spec's value.
std::vector<Variation> variations(const Spec& spec, const std::vector<std::string>& vary) {
  auto nominal = [&spec](const std::string& path) { return spec.value(path); };
  std::vector<Variation> out;
  for (const auto& [path, dist] : spec.dispersion())
    out.push_back({path, parse_distribution(dist, spec.value(path))});
  std::vector<std::string> given;
  for (const std::string& text : vary) {
    Variation v = parse_variation(text, nominal);
    if (std::find(given.begin(), given.end(), v.path) != given.end())
      throw UsageError(fmt::format("--vary {:.100}: the leaf is given twice", v.path));
    given.push_back(v.path);
    const auto same =
        std::find_if(out.begin(), out.end(), [&](const Variation& w) { return w.path == v.path; });
    if (same != out.end())
      *same = std::move(v);
    else
      out.push_back(std::move(v));
  }
  if (out.empty()) {
    throw UsageError(
        "dispersion needs a distribution: --vary PATH=DISTRIBUTION or the spec's \"dispersion\" "
        "section");
  }
  return out;
}

DispersionSettings settings_of(const DispersionOptions& o, const Spec& spec) {
  DispersionSettings settings;
  settings.vary = variations(spec, o.vary);
  settings.samples = o.samples;
  settings.seed = seed_of(o.seed);
  settings.threads = o.threads
                         ? static_cast<int>(o.threads)
                         : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  settings.selection = StrategySet::of(o.strategies);
  if (!o.shard.empty()) {
    const auto [k, n] = parse_shard(o.shard);
    settings.first = (k - 1) * o.samples / n;
    settings.count = k * o.samples / n - settings.first;
  }
  return settings;
}

// The samples' file: CSV when its name ends in .csv (the header in the first shard only), else
// JSON Lines.
void write_samples(OutputSink& out, const std::string& name, const DispersionResult& r,
                   bool first_shard) {
  const bool csv = name.size() > 4 && name.compare(name.size() - 4, 4, ".csv") == 0;
  std::string text = csv ? samples_csv(r) : samples_jsonl(r);
  if (csv && !first_shard)
    text.erase(0, text.find('\n') + 1);
  out.write(text);
  out.commit();
}

// Exit 4, with the reasons on stderr, when a strategy has no nominal burn or samples failed.
int exit_code(const DispersionResult& r) {
  int code = kExitSuccess;
  for (const StrategyDispersion& d : r.strategies) {
    if (!d.nominal_error.empty()) {
      std::fprintf(stderr, "apogee: %s %.300s; the other strategies are computed\n",
                   info(d.strategy).cli_name, d.nominal_error.c_str());
      code = kExitCasesFailed;
    } else if (d.failed) {
      std::fprintf(stderr, "apogee: %s: %zu of %zu samples failed (first: %.300s)\n",
                   info(d.strategy).cli_name, d.failed, d.flights.size(), d.first_failure.c_str());
      code = kExitCasesFailed;
    }
  }
  return code;
}

int run_dispersion_command(const DispersionOptions& o) {
  if (o.robust && !std::isfinite(*o.robust))
    throw UsageError("--robust: the percentile must be a number from 0 to 100");
  check_distinct_outputs(o.output, "-o", o.samples_output, "--samples-out");
  const Spec spec = load_spec(o.spec);
  const DispersionSettings settings = settings_of(o, spec);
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
  if (samples_out)
    write_samples(*samples_out, o.samples_output, r, settings.first == 0);
  out.commit();
  return exit_code(r);
}

}  // namespace

std::function<int()> setup_dispersion(CLI::App& app) {
  auto o = std::make_shared<DispersionOptions>();
  add_spec_options(app, o->spec);
  app.add_option("--vary", o->vary,
                 "A spec leaf and its distribution, PATH=normal:MEAN:SD, PATH=uniform:LO:HI or "
                 "PATH=triangular:LO:MODE:HI (e.g. vehicle.drag_coefficient=normal:0.9:0.05); the "
                 "width may be a percentage of the center (normal:0.9:5% is SD 0.045; "
                 "uniform:C:P% and triangular:C:P% have the half-width P% of C) and the center "
                 "`nominal`, the spec's value (normal:nominal:10%); repeatable, one leaf once, "
                 "after the spec's \"dispersion\" section (replacing it for the same leaf); the "
                 "nominal case has each leaf at its mean")
      ->type_name("PATH=DIST");
  app.add_option("--samples", o->samples, fmt::format("Samples (default {})", o->samples))
      ->check(CLI::Range(std::size_t{2}, std::size_t{100'000'000}))
      ->type_name("N");
  app.add_option("--seed", o->seed,
                 fmt::format("Seed, a whole number from 0 to 2^64 - 1 (default {}); sample i "
                             "draws from (seed, i) alone, so the samples do not depend on "
                             "--threads or --shard",
                             o->seed))
      ->type_name("S");
  add_strategies_option(
      app, o->strategies, all_strategies(),
      fmt::format("Strategies ({}: its nominal mass-flow schedule flown open "
                  "loop; {}: the motor as it is), those that apply",
                  info(Strategy::kOptimal).cli_name, info(Strategy::kThrustCurve).cli_name));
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
  add_output_option(app, o->output, "the summary");
  app.add_option("--samples-out", o->samples_output,
                 "Write every sample (its values, each strategy's apogee and peak loads) to FILE: "
                 "CSV when FILE ends in .csv, else JSON Lines")
      ->type_name("FILE");
  return [o] { return run_dispersion_command(*o); };
}

}  // namespace apogee::cli

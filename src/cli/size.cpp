// apogee size: how big the rocket must be (docs/reference/dispersion.md): the value of one
// spec leaf at which each strategy's optimal apogee reaches a target.

#include <algorithm>
#include <cstdio>

#include <fmt/format.h>

#include "apogee/case/sizing.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/atomic_file.hpp"
#include "apogee/io/json_writer.hpp"
#include "apogee/io/size_output.hpp"
#include "common.hpp"
#include "subcommands.hpp"

namespace apogee::cli {
namespace {

struct SizeOptions {
  SpecOptions spec;
  double target_m = 0;
  std::string solve_for;
  std::string bounds;
  std::vector<Strategy> strategies;
  FormatChoice format{std::nullopt, Format::kJson};
  std::string output;
};

// The leaf's value in the spec (after --set), or nothing.
std::optional<double> nominal_value(const Spec& spec, const std::string& path) {
  const auto dot = path.find('.');
  const nlohmann::ordered_json& doc = spec.resolved();
  const nlohmann::ordered_json* v = &doc;
  for (const std::string& key :
       dot == std::string::npos
           ? std::vector<std::string>{path}
           : std::vector<std::string>{path.substr(0, dot), path.substr(dot + 1)}) {
    if (!v->is_object() || !v->contains(key))
      return std::nullopt;
    v = &(*v)[key];
  }
  return v->is_number() ? std::optional<double>(v->get<double>()) : std::nullopt;
}

// The leaf sized by default: the propellant mass or the mass ratio the spec gives; on a motor
// spec, which has neither, the dry mass (the ballast to a target).
std::string default_leaf(const Spec& spec) {
  for (const char* path : {"vehicle.propellant_mass_kg", "vehicle.mass_ratio"}) {
    if (nominal_value(spec, path))
      return path;
  }
  return "vehicle.dry_mass_kg";
}

int run_size(const SizeOptions& o) {
  const Spec spec = load_spec(o.spec);
  if (spec.case_count() > 1)
    spec.sample({}, "size");  // the usage error naming the swept leaf
  const SizeQuestion q{o.solve_for.empty() ? default_leaf(spec) : o.solve_for, o.target_m};
  const std::string origin = fmt::format("--solve-for {:.100}", q.path);
  const std::optional<double> nominal = nominal_value(spec, q.path);
  if (!nominal) {
    spec.sample({{q.path, 1.0}}, origin);  // an unknown leaf: the usage error naming it
    throw UsageError(fmt::format(
        "{}: the spec gives no number there (give it a nominal value, e.g. --set {:.100}=VALUE)",
        origin, q.path));
  }
  // Default bounds: a mass ratio in (1, 1000], any other leaf within a factor 1000 of its value.
  auto [lo, hi] = q.path == "vehicle.mass_ratio" ? std::pair{1.0 + 1e-9, 1000.0}
                                                 : std::pair{*nominal / 1000.0, *nominal * 1000.0};
  if (!o.bounds.empty())
    std::tie(lo, hi) = parse_bounds(o.bounds, "--bounds");
  auto case_at = [&](double x) { return spec.sample({{q.path, x}}, origin).spec; };
  case_at(*nominal);  // a value breaking its leaf's rule: an input error before any search
  check_motor_strategy(spec, std::find(o.strategies.begin(), o.strategies.end(),
                                       Strategy::kThrustCurve) != o.strategies.end());
  std::vector<Strategy> strategies = StrategySet::of(o.strategies).list();
  std::erase_if(strategies, [&](Strategy s) { return info(s).needs_motor && !spec.has_motor(); });
  OutputSink out(o.output);
  std::vector<SizingResult> results;
  results.reserve(strategies.size());
  for (Strategy s : strategies)
    results.push_back(size_for_apogee(case_at, s, q.path, *nominal, o.target_m, lo, hi));
  const Format format = o.format.resolve(o.output);
  if (format == Format::kCsv)
    out.write(sizing_csv(q, results));
  else if (format == Format::kTable)
    out.write(sizing_table(q, results));
  else
    out.write(to_json_text(sizing_json(spec, q, results)) + "\n");
  out.commit();
  int code = kExitSuccess;
  for (const SizingResult& r : results) {
    if (!r.ok()) {
      std::fprintf(stderr, "apogee: %s has no value: %.300s\n", info(r.strategy).cli_name,
                   r.error.c_str());
      code = kExitCasesFailed;
    }
  }
  return code;
}

}  // namespace

std::function<int()> setup_size(CLI::App& app) {
  auto o = std::make_shared<SizeOptions>();
  add_spec_options(app, o->spec);
  app.add_option("--target-apogee-m", o->target_m, "The apogee to reach, m")
      ->required()
      ->check(positive_number())
      ->type_name("H");
  app.add_option("--solve-for", o->solve_for,
                 "The spec leaf to size, any numeric leaf, e.g. vehicle.propellant_mass_kg, "
                 "vehicle.mass_ratio, vehicle.diameter_m, vehicle.dry_mass_kg (default: the "
                 "propellant mass or the mass ratio the spec gives, the dry mass on a motor "
                 "spec); the answer is where the strategy's apogee equals the target, the "
                 "smallest value that reaches it when the apogee grows with the leaf")
      ->type_name("PATH");
  app.add_option("--bounds", o->bounds,
                 "Where to look, LO:HI (default: a mass ratio in (1, 1000], any other leaf within "
                 "a factor 1000 of the spec's value)")
      ->type_name("LO:HI");
  add_strategies_option(app, o->strategies, all_strategies(),
                        fmt::format("Strategies ({}: the motor as it is, e.g. the ballast that "
                                    "flies it to the target), those that apply",
                                    info(Strategy::kThrustCurve).cli_name));
  add_format_option(app, o->format, {Format::kJson, Format::kCsv, Format::kTable});
  add_output_option(app, o->output, "the values");
  return [o] { return run_size(*o); };
}

}  // namespace apogee::cli

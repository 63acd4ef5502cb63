// apogee size: how big the rocket must be (README "Dispersion and sizing"): the value of one
// spec leaf at which each strategy's optimal apogee reaches a target.

#include <fmt/format.h>

#include "apogee/case/sizing.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/atomic_file.hpp"
#include "apogee/io/design_report.hpp"
#include "apogee/io/json_writer.hpp"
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
  Format format = Format::kJson;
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

int run_size(const SizeOptions& o) {
  const Spec spec = load_spec(o.spec);
  if (spec.case_count() > 1)
    spec.sample({}, "size");  // the usage error naming the swept leaf
  std::string path = o.solve_for;
  if (path.empty())
    path = nominal_value(spec, "vehicle.propellant_mass_kg") ? "vehicle.propellant_mass_kg"
                                                             : "vehicle.mass_ratio";
  const std::optional<double> nominal = nominal_value(spec, path);
  if (!nominal) {
    throw UsageError(fmt::format(
        "--solve-for {:.100}: the spec gives no number there (give it a nominal value)", path));
  }
  // Default bounds: a mass ratio in (1, 1000], any other leaf within a factor 1000 of its value.
  auto [lo, hi] = path == "vehicle.mass_ratio" ? std::pair{1.0 + 1e-9, 1000.0}
                                               : std::pair{*nominal / 1000.0, *nominal * 1000.0};
  if (!o.bounds.empty())
    std::tie(lo, hi) = parse_bounds(o.bounds, "--bounds");
  const std::string origin = fmt::format("--solve-for {}", path);
  auto case_at = [&](double x) { return spec.sample({{path, x}}, origin).spec; };
  case_at(*nominal);  // a swept spec or an unknown leaf: a usage error before any search
  std::vector<Strategy> strategies = o.strategies;
  if (strategies.empty())
    strategies = {Strategy::kConstantQ, Strategy::kConstantMdot, Strategy::kOptimal};
  OutputSink out(o.output);
  std::vector<SizingResult> results;
  results.reserve(strategies.size());
  for (Strategy s : strategies)
    results.push_back(size_for_apogee(case_at, s, path, *nominal, o.target_m, lo, hi));
  if (o.format == Format::kCsv)
    out.write(sizing_csv(path, o.target_m, results));
  else
    out.write(to_json_text(sizing_json(spec, path, o.target_m, results)) + "\n");
  out.commit();
  return kExitSuccess;
}

}  // namespace

std::function<int()> setup_size(CLI::App& app) {
  auto o = std::make_shared<SizeOptions>();
  add_spec_options(app, o->spec);
  app.add_option("--target-apogee-m", o->target_m, "The apogee to reach, m")
      ->required()
      ->check(CLI::PositiveNumber)
      ->type_name("H");
  app.add_option("--solve-for", o->solve_for,
                 "The spec leaf to size, e.g. vehicle.propellant_mass_kg, vehicle.mass_ratio or "
                 "vehicle.diameter_m (default: the propellant mass or the mass ratio the spec "
                 "gives); the answer is where the optimal apogee equals the target, the smallest "
                 "value that reaches it when the apogee grows with the leaf")
      ->type_name("PATH");
  app.add_option("--bounds", o->bounds,
                 "Where to look, LO:HI (default: a mass ratio in (1, 1000], any other leaf within "
                 "a factor 1000 of the spec's value)")
      ->type_name("LO:HI");
  app.add_option("--strategy", o->strategies,
                 "Strategies, a comma list of constant-q, constant-mdot and optimal (default all)")
      ->delimiter(',')
      ->transform(strategy_names({{"constant-q", Strategy::kConstantQ},
                                  {"constant-mdot", Strategy::kConstantMdot},
                                  {"optimal", Strategy::kOptimal}}))
      ->type_name("LIST");
  add_format_option(app, o->format, false);
  app.add_option("-o,--output", o->output, "Write to FILE atomically instead of standard output")
      ->type_name("FILE");
  return [o] { return run_size(*o); };
}

}  // namespace apogee::cli

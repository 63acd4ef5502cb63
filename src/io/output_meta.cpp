// The meta block, a case's head and its derived values: what every output shares.

#include "apogee/io/output_meta.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/case/case_solver.hpp"
#include "apogee/io/csv.hpp"
#include "apogee/io/json_writer.hpp"
#include "apogee/io/optimize_output.hpp"
#include "apogee/io/simulate_output.hpp"
#include "apogee/version.hpp"

namespace apogee {

using nlohmann::ordered_json;

ordered_json number_or_null(double x) {
  return std::isnan(x) ? ordered_json(nullptr) : ordered_json(x);
}

std::string number_or_empty(double x) {
  return std::isnan(x) ? std::string() : format_number(x);
}

namespace {

ordered_json models_json(const std::vector<std::string>& lines) {
  return {{"atmosphere", lines.at(0)},
          {"gravity", lines.at(1)},
          {"thrust", lines.at(2)},
          {"drag_coefficient", lines.at(3)}};
}

// What meta says of itself: how the run was made, not what it found.
constexpr const char* kMetaBookkeeping[] = {"meta.tool_version", "meta.spec", "meta.solver",
                                            "meta.resolved_spec.solver", "meta.bookkeeping"};

}  // namespace

// optimize 2: a status per strategy (its failure in its place), the loads, flyable and the
// limits of every strategy; simulate 3 and curve 2: a case's "status" (and the CSV's status,
// error columns), failed cases written in place; size 3: a status per strategy, no
// value_on_bound (a value always flies to the target); dispersion 2: a status per strategy.
int schema_version(const std::string& schema) {
  if (schema == kSimulateSchema || schema == kSizeSchema)
    return 3;
  return 2;
}

std::vector<std::string> bookkeeping_fields(const std::string& schema) {
  std::vector<std::string> out(std::begin(kMetaBookkeeping), std::end(kMetaBookkeeping));
  std::vector<std::string> own;
  if (schema == kOptimizeSchema || schema == kSimulateSchema)  // simulate's `optimal` is optimize's
    own = optimize_bookkeeping();
  for (std::string& f : own) {
    if (std::find(out.begin(), out.end(), f) == out.end())
      out.push_back(std::move(f));
  }
  return out;
}

ordered_json meta_json(const Spec& spec, const std::string& schema) {
  // Model names do not sweep: the first case's solvers describe every case.
  const SolverDescription d = make_case_solver(spec.at(0).spec)->describe();
  ordered_json meta;
  meta["schema"] = schema;
  meta["schema_version"] = schema_version(schema);
  meta["tool"] = "apogee";
  meta["tool_version"] = kToolVersion;
  meta["spec"] = spec.source();
  meta["case_count"] = spec.case_count();
  meta["swept"] = spec.swept_paths();
  meta["case_order"] = "cartesian product of meta.swept, the first varying slowest";
  ordered_json solver = ordered_json::object();
  for (const auto& [key, text] : d.methods)
    solver[key] = text;
  meta["solver"] = std::move(solver);
  meta["assumptions"] = d.assumptions;
  meta["resolved_spec"] = spec.resolved();
  if (!spec.notes().empty())
    meta["notes"] = spec.notes();
  if (!d.models.empty()) {
    meta["models"] = models_json(d.models);
    if (spec.sweeps_motors())  // the first case's motor is not every case's
      meta["models"]["thrust"] =
          "the motor of each case (engine.thrust_curve is swept): see its "
          "derived.models.thrust";
  }
  meta["bookkeeping"] = bookkeeping_fields(schema);
  return meta;
}

ordered_json case_head_json(const Case& c, const char* status) {
  ordered_json j;
  j["case"] = c.index;
  j["parameters"] = parameters_json(c);
  j["status"] = status;
  return j;
}

ordered_json derived_json(const CaseSpec& s, const std::vector<std::string>& models) {
  const PaperModel m = s.paper_model();
  ordered_json d;
  d["jet_velocity_m_s"] = s.jet_velocity_m_s;
  d["drag_constant_kg_m"] = m.K;
  d["air_density_kg_m3"] = s.air_density_kg_m3;
  d["launch_mass_kg"] = s.launch_mass_kg;
  d["propellant_mass_kg"] = s.propellant_mass_kg();
  d["dry_mass_kg"] = s.dry_mass_kg;
  d["mass_ratio"] = m.mass_ratio();
  d["ideal_delta_v_m_s"] = m.ideal_delta_v();
  d["liftoff_mass_flow_kg_s"] = m.m_o * m.g / m.v_j;
  if (!models.empty())
    d["models"] = models_json(models);
  return d;
}

ordered_json parameters_json(const Case& c) {
  ordered_json p = ordered_json::object();
  for (const auto& [path, value] : c.parameters)
    p[path] = value;
  for (const auto& [path, text] : c.text_parameters)
    p[path] = text;
  return p;
}

std::vector<std::string> parameter_cells(const Case& c) {
  std::vector<std::string> cells;
  for (const auto& [path, value] : c.parameters)
    cells.push_back(fmt::format("{:g}", value));
  for (const auto& [path, text] : c.text_parameters)
    cells.push_back(text);
  return cells;
}

std::string swept_csv_names(const Spec& spec) {
  std::string names;
  for (const auto& p : spec.swept_paths()) {
    names += ',';
    append_csv_field(names, p);
  }
  return names;
}

std::string csv_case_prefix(const Case& c) {
  std::string prefix = std::to_string(c.index);
  for (const auto& [path, value] : c.parameters) {
    prefix += ',';
    append_number(prefix, value);
  }
  for (const auto& [path, text] : c.text_parameters) {
    prefix += ',';
    append_csv_field(prefix, text);
  }
  return prefix;
}

}  // namespace apogee

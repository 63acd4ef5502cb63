#include "apogee/io/report.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/units.hpp"
#include "apogee/io/compare.hpp"
#include "apogee/io/design_report.hpp"
#include "apogee/io/json_writer.hpp"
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

ordered_json not_applicable() {
  return {{"applicable", false}, {"message", kNotApplicable}};
}

ordered_json models_json(const std::vector<std::string>& lines) {
  return {{"atmosphere", lines.at(0)},
          {"gravity", lines.at(1)},
          {"thrust", lines.at(2)},
          {"drag_coefficient", lines.at(3)}};
}

ordered_json root_json(const ScalarRoot& r) {
  ordered_json j;
  j["found"] = r.found;
  j["evaluations"] = r.evaluations;
  if (!r.found) {
    j["message"] = r.message;
  }
  return j;
}

// "I,P1,P2,...": the case number and its swept parameters, the start of every CSV row.
std::string csv_prefix(const Case& c) {
  std::string prefix = fmt::format("{}", c.index);
  for (const auto& [path, value] : c.parameters)
    prefix += "," + format_number(value);
  return prefix;
}

std::string csv_parameter_names(const Spec& spec) {
  std::string names;
  for (const auto& p : spec.swept_paths())
    names += "," + csv_field(p);
  return names;
}

// The case, its parameters and derived values: the first keys of every case object.
ordered_json case_head(const Case& c, const std::vector<std::string>& models) {
  ordered_json j;
  j["case"] = c.index;
  j["parameters"] = parameters_json(c);
  j["status"] = "ok";
  j["derived"] = derived_json(c.spec, models);
  return j;
}

}  // namespace

// simulate 3 and curve 2: a case's "status" (and the CSV's status, error columns), failed
// cases written in place. size 2: "value_on_bound".
int schema_version(const std::string& schema) {
  if (schema == kSimulateSchema)
    return 3;
  return schema == kCurveSchema || schema == kSizeSchema ? 2 : 1;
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
  if (!d.models.empty())
    meta["models"] = models_json(d.models);
  meta["bookkeeping"] =
      std::vector<std::string>(std::begin(kBookkeepingFields), std::end(kBookkeepingFields));
  return meta;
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
  for (const auto& [path, value] : c.parameters) {
    p[path] = value;
  }
  return p;
}

ordered_json search_json(const SearchSummary& summary, const char* unit) {
  const ScalarOptimum& s = summary.result;
  ordered_json j;
  j["status"] = s.status;
  j["nlopt_code"] = s.nlopt_code;
  j["evaluations"] = s.evaluations;
  j[fmt::format("lower_bound_{}", unit)] = summary.lo;
  j[fmt::format("upper_bound_{}", unit)] = summary.hi;
  j["on_bound"] = s.on_bound();
  if (s.on_bound()) {
    j["message"] = fmt::format(
        "the optimum sits on the {} bound: the true optimum may lie outside the search interval",
        s.at_lower_bound ? "lower" : "upper");
  }
  return j;
}

void put_trajectory(ordered_json& j, const Trajectory& t) {
  j["burnout_velocity_m_s"] = t.burnout_velocity_m_s;
  j["burn_time_s"] = t.burn_time_s;
  j["burnout_altitude_m"] = t.burnout_altitude_m;
  j["coast_altitude_m"] = t.coast_altitude_m;
  j["apogee_m"] = t.apogee_m;
  j["apogee_time_s"] = t.apogee_time_s();
}

const char* structure_id(GoddardStructure s) {
  switch (s) {
    case GoddardStructure::kImpulse:
      return "impulse_coast";
    case GoddardStructure::kImpulseArc:
      return "impulse_arc_coast";
    case GoddardStructure::kFullThrust:
      return "full_thrust_coast";
    case GoddardStructure::kFullThrustArc:
      return "full_thrust_arc_coast";
  }
  return "?";
}

namespace {

ordered_json semi_analytic_json(const GoddardResult& g, double dry_mass_kg) {
  ordered_json j;
  j["method"] = "semi_analytic";
  j["structure"] = structure_id(g.structure);
  j["max_thrust_N"] = g.max_thrust ? ordered_json(*g.max_thrust) : ordered_json(nullptr);
  j["boost_end_time_s"] = g.boost_end.t;
  j["boost_end_velocity_m_s"] = g.boost_end.v;
  j["boost_end_mass_kg"] = g.boost_end.m;
  j["boost_end_altitude_m"] = g.boost_end.h;
  j["impulse_propellant_kg"] = g.impulse_mass;
  put_trajectory(j, g.trajectory);
  j["singular_arc"] = g.has_arc;
  if (g.has_arc) {
    j["arc_thrust_start_N"] = g.arc_thrust_start;
    j["arc_thrust_end_N"] = g.arc_thrust_end;
    j["arc_propellant_kg"] = g.boost_end.m - dry_mass_kg;
  }
  return j;
}

// The paper's model under a max-q limit: the impulse onto the limit speed, the boundary arc,
// the singular arc (when the surface's speed falls below the limit before burnout), the coast.
ordered_json max_q_json(const GoddardMaxQ& q, double dry_mass_kg) {
  ordered_json j;
  j["method"] = "semi_analytic_max_q";
  j["structure"] = q.has_arc ? "impulse_max_q_arc_coast" : "impulse_max_q_coast";
  j["max_dynamic_pressure_Pa"] = q.q_max_Pa;
  j["limit_velocity_m_s"] = q.v_limit_m_s;
  j["impulse_propellant_kg"] = q.impulse_mass;
  j["max_q_end_time_s"] = q.boundary_end_t;
  j["max_q_end_altitude_m"] = q.boundary_end_h;
  j["max_q_propellant_kg"] = q.boundary_start_m - q.boundary_end_m;
  put_trajectory(j, q.trajectory);
  j["singular_arc"] = q.has_arc;
  if (q.has_arc)
    j["arc_propellant_kg"] = q.boundary_end_m - dry_mass_kg;
  return j;
}

ordered_json direct_json(const GeneralDirectOptimum& o) {
  const DirectResult& d = o.result;
  ordered_json j;
  j["method"] = "direct";
  j["structure"] = direct_structure(d.arcs);
  j["segments"] = o.settings.segments;
  j["max_thrust_N"] = o.max_thrust ? ordered_json(*o.max_thrust) : ordered_json(nullptr);
  j["max_mass_flow_kg_s"] =
      o.max_mass_flow ? ordered_json(*o.max_mass_flow) : ordered_json(nullptr);
  put_trajectory(j, o.trajectory());
  j["apogee_error_estimate_m"] = o.apogee_error_estimate_m;
  j["warm_start_apogee_m"] = d.warm_start_apogee_m;
  j["propellant_kg"] = d.flight.propellant_kg;
  j["optimizer"] = {{"status", d.status},
                    {"nlopt_code", d.nlopt_code},
                    {"converged", d.converged()},
                    {"evaluations", d.evaluations}};
  std::vector<double> durations, flows;
  for (const DirectSegment& s : d.program) {
    durations.push_back(s.duration_s);
    flows.push_back(s.mass_flow_kg_s);
  }
  j["program"] = {{"duration_s", durations}, {"mass_flow_kg_s", flows}, {"arc", d.arcs}};
  return j;
}

ordered_json optional_number(const std::optional<double>& x) {
  return x ? ordered_json(*x) : ordered_json(nullptr);
}

ordered_json conditions_json(const OptimalityChecks& c) {
  return {{"satisfied", c.satisfied},
          {"failure", c.failure.empty() ? ordered_json(nullptr) : ordered_json(c.failure)},
          {"surface_residual_max", c.max_surface_residual},
          {"mach_hold_residual_max", c.max_mach_hold_residual},
          {"legendre_clebsch_min", c.min_legendre_clebsch},
          {"arc_switching_max", c.max_arc_switching},
          {"full_thrust_switching_min", c.min_boost_switching},
          {"coast_switching_max", c.max_coast_switching},
          {"hamiltonian_max", c.max_hamiltonian},
          {"apogee_costate", c.apogee_costate},
          {"dynamic_pressure_excess_max", c.max_dynamic_pressure_excess},
          {"max_q_arc_residual_max", c.max_boundary_residual}};
}

// A phase's name in the structures: kBoost (the largest flow allowed) is "full_thrust".
const char* phase_name(GoddardPhase p) {
  return p == GoddardPhase::kBoost ? "full_thrust" : to_string(p);
}

// The phases of a program of the indirect method or of the shooting.
ordered_json phases_json(const std::vector<IndirectPhase>& phases) {
  ordered_json out = ordered_json::array();
  for (const IndirectPhase& p : phases) {
    out.push_back({{"phase", phase_name(p.kind)},
                   {"start_time_s", p.t_start},
                   {"end_time_s", p.t_end},
                   {"propellant_kg", p.x_start[kMass] - p.x_end[kMass]}});
  }
  return out;
}

ordered_json indirect_json(const GeneralIndirectOptimum& o) {
  const IndirectResult& r = o.result;
  ordered_json j;
  j["method"] = "indirect";
  j["structure"] = r.structure;
  j["max_thrust_N"] = optional_number(o.max_thrust);
  j["max_mass_flow_kg_s"] = optional_number(o.max_mass_flow);
  j["boost_end_time_s"] = r.boost_end_time;
  j["boost_end_velocity_m_s"] = r.boost_end[kVelocity];
  j["boost_end_mass_kg"] = r.boost_end[kMass];
  j["boost_end_altitude_m"] = r.boost_end[kAltitude];
  j["impulse_propellant_kg"] = r.impulse_mass;
  put_trajectory(j, o.trajectory());
  j["apogee_error_estimate_m"] = o.apogee_error_estimate_m;
  j["singular_arc"] = r.has_arc;
  if (r.has_arc) {
    j["arc_thrust_start_N"] = r.arc_thrust_start;
    j["arc_thrust_end_N"] = r.arc_thrust_end;
    j["arc_exit_time_s"] = optional_number(r.arc_exit_time);
  }
  j["phases"] = phases_json(r.phases);
  j["conditions"] = conditions_json(r.checks);
  return j;
}

// The shooting's solution: its structure and flight as the indirect method's, and the Newton
// iteration with each switch (the end of each phase but the last: its duration, or the
// impulse's speed, and the apogee's derivative in it).
ordered_json shooting_json(const GeneralShootingOptimum& o) {
  const ShootingResult& r = o.result;
  ordered_json j;
  j["method"] = "shooting";
  j["structure"] = r.program.structure;
  j["start"] = o.start;
  j["max_thrust_N"] = optional_number(o.max_thrust);
  j["max_mass_flow_kg_s"] = optional_number(o.max_mass_flow);
  j["impulse_propellant_kg"] = r.program.impulse_mass;
  put_trajectory(j, o.trajectory());
  j["apogee_error_estimate_m"] = o.apogee_error_estimate_m;
  j["propellant_kg"] = r.program.flight.propellant_kg;
  j["singular_arc"] = r.program.has_arc;
  j["phases"] = phases_json(r.program.phases);
  ordered_json switches = ordered_json::array();
  for (std::size_t i = 0; i < r.structure.parameters.size(); ++i) {
    const GoddardPhase k = r.structure.phases[i];
    const bool impulse = k == GoddardPhase::kImpulse;
    switches.push_back(
        {{"phase", phase_name(k)},
         {impulse ? "velocity_gain_m_s" : "duration_s", r.structure.parameters[i]},
         {impulse ? "apogee_gradient_m_per_m_s" : "apogee_gradient_m_s", r.gradient[i]}});
  }
  j["newton"] = {{"converged", r.converged},
                 {"status", r.status},
                 {"iterations", r.iterations},
                 {"flights", r.flights},
                 {"stationarity", r.stationarity},
                 {"dynamic_pressure_excess_max", r.max_dynamic_pressure_excess},
                 {"switches", std::move(switches)}};
  return j;
}

// The peak loads of a flight (README "Flight limits"): null where unknown (an impulse's thrust
// and acceleration, the Mach number without a speed of sound).
ordered_json loads_json(const FlightLoads& l) {
  ordered_json j;
  auto put = [&](const char* name, const char* unit, const Peak& p) {
    j[fmt::format("max_{}_{}", name, unit)] = number_or_null(p.value);
    j[fmt::format("max_{}_time_s", name)] = number_or_null(p.time_s);
  };
  put("thrust", "N", l.thrust_N);
  put("acceleration", "m_s2", l.acceleration_m_s2);
  j["max_acceleration_g"] = number_or_null(l.acceleration_m_s2.value / units::kStandardGravity);
  put("dynamic_pressure", "Pa", l.dynamic_pressure_Pa);
  j["max_mach"] = number_or_null(l.mach.value);
  j["max_mach_time_s"] = number_or_null(l.mach.time_s);
  if (l.impulse)
    j["impulse"] = true;
  return j;
}

// A simple strategy's loads and, under limits, the limit that binds and the unconstrained
// optimum.
void put_loads(ordered_json& j, const StrategyOptimum& s, const char* decision_key) {
  j["loads"] = loads_json(s.loads);
  if (const auto& l = s.limited) {
    ordered_json free;
    free[decision_key] = l->unconstrained_decision;
    put_trajectory(free, l->unconstrained.trajectory);
    free["loads"] = loads_json(l->unconstrained.loads);
    j["limits"] = {{"active", l->active.empty() ? ordered_json(nullptr) : ordered_json(l->active)},
                   {"unconstrained", std::move(free)}};
  }
}

bool infeasible(const StrategyOptimum& s) {
  return s.limited && !s.limited->infeasible.empty();
}

// A strategy none of whose burns keeps within the limits: why, and its unconstrained optimum.
ordered_json infeasible_json(const StrategyOptimum& s, const char* decision_key) {
  ordered_json j;
  j["status"] = "infeasible";
  j["error"] = s.limited->infeasible;
  put_loads(j, s, decision_key);
  return j;
}

ordered_json constant_q_json(const StrategyOptimum& q, double optimal_apogee_m) {
  ordered_json cq;
  cq["q_m_s"] = q.decision;
  put_trajectory(cq, q.trajectory);
  cq["apogee_error_estimate_m"] = q.apogee_error_estimate_m;
  cq["search"] = search_json(q.search, "m_s");
  put_loads(cq, q, "q_m_s");
  if (const auto& k = q.constant_q_checks) {
    ordered_json root = root_json(k->root);
    if (k->root.found) {
      root["q_m_s"] = k->root.x;
      put_trajectory(root, *k->root_trajectory);
      root["relative_gap_q"] = (q.decision - k->root.x) / k->root.x;
      root["apogee_gap_m"] = q.trajectory.apogee_m - k->root_trajectory->apogee_m;
    }
    cq["stationarity_root"] = std::move(root);
    ordered_json implicit;
    put_trajectory(implicit, k->implicit);
    implicit["apogee_error_estimate_m"] = k->implicit_error.error;
    implicit["apogee_extrapolated_m"] = k->implicit_error.extrapolated;
    cq["implicit_scheme"] = std::move(implicit);
  } else {
    cq["stationarity_root"] = not_applicable();
    cq["implicit_scheme"] = not_applicable();
  }
  if (!std::isnan(optimal_apogee_m))
    cq["apogee_fraction_of_optimal"] = q.trajectory.apogee_m / optimal_apogee_m;
  return cq;
}

ordered_json approximate_json(const std::optional<ApproximateFlowCheck>& a, double real_apogee_m) {
  if (!a) {
    return {{"available", false}, {"message", kNotApplicable}};
  }
  ordered_json j;
  j["available"] = !a->unavailable.has_value();
  if (a->unavailable) {
    j["message"] = *a->unavailable;
    return j;
  }
  j["mass_flow_kg_s"] = a->mass_flow_kg_s;
  put_trajectory(j, a->trajectory);
  ordered_json root = root_json(a->root);
  root["burnout_velocity_m_s"] = a->root.x;
  j["stationarity_root"] = std::move(root);
  ordered_json flown;
  put_trajectory(flown, a->flown);
  flown["apogee_loss_m"] = real_apogee_m - a->flown.apogee_m;
  j["flown_with_implicit_scheme"] = std::move(flown);
  return j;
}

ordered_json constant_mdot_json(const StrategyOptimum& f, double thrust_to_weight,
                                double optimal_apogee_m) {
  ordered_json cf;
  cf["mass_flow_kg_s"] = f.decision;
  put_trajectory(cf, f.trajectory);
  cf["apogee_error_estimate_m"] = f.apogee_error_estimate_m;
  if (f.apogee_extrapolated_m)
    cf["apogee_extrapolated_m"] = *f.apogee_extrapolated_m;
  cf["thrust_to_weight_at_launch"] = thrust_to_weight;
  cf["search"] = search_json(f.search, "kg_s");
  put_loads(cf, f, "mass_flow_kg_s");
  cf["approximate"] = approximate_json(f.approximate, f.trajectory.apogee_m);
  if (!std::isnan(optimal_apogee_m))
    cf["apogee_fraction_of_optimal"] = f.trajectory.apogee_m / optimal_apogee_m;
  return cf;
}

// The motor as it is, its best time scale, and each one's fraction of the optimal program.
ordered_json thrust_curve_json(const MotorResult& r, double optimal_apogee_m) {
  const Motor& m = r.motor;
  const ThrustCurve& c = m.curve;
  ordered_json j;
  j["motor"] = m.name;
  j["total_impulse_Ns"] = c.total_impulse_Ns();
  j["propellant_mass_kg"] = m.propellant_mass_kg;
  j["motor_mass_kg"] = m.total_mass_kg;
  j["exhaust_velocity_m_s"] = m.exhaust_velocity_m_s();
  j["isp_s"] = m.exhaust_velocity_m_s() / units::kStandardGravity;
  j["curve_burn_time_s"] = c.burn_time_s();
  j["peak_thrust_N"] = c.peak_thrust_N();
  j["average_thrust_N"] = c.total_impulse_Ns() / c.burn_time_s();
  j["time_scale"] = 1.0;
  j["liftoff_time_s"] = r.as_is.liftoff_time_s;
  put_trajectory(j, r.as_is.trajectory);
  j["apogee_error_estimate_m"] = r.apogee_error_estimate_m;
  j["loads"] = loads_json(r.as_is_loads);
  j["broken_limits"] = r.as_is_broken_limits;
  ordered_json best;
  best["time_scale"] = r.best_time_scale;
  best["liftoff_time_s"] = r.best.liftoff_time_s;
  put_trajectory(best, r.best.trajectory);
  best["apogee_gain_m"] = r.best.trajectory.apogee_m - r.as_is.trajectory.apogee_m;
  best["search"] = search_json(r.search, "time_scale");
  best["loads"] = loads_json(r.best_loads);
  if (!r.best_active_limit.empty()) {
    best["active_limit"] = r.best_active_limit;
    best["unconstrained_time_scale"] = r.best_unconstrained_time_scale;
    if (!r.best_infeasible.empty())
      best["infeasible"] = r.best_infeasible;
  }
  if (!std::isnan(optimal_apogee_m))
    best["apogee_fraction_of_optimal"] = r.best.trajectory.apogee_m / optimal_apogee_m;
  j["best_time_scale"] = std::move(best);
  if (!std::isnan(optimal_apogee_m))
    j["apogee_fraction_of_optimal"] = r.as_is.trajectory.apogee_m / optimal_apogee_m;
  return j;
}

}  // namespace

// The method that gives the result, then the direct method as a check of it, or the reason
// the direct method stands in for the indirect one.
ordered_json optimal_json(const OptimalProgram& o) {
  ordered_json j =
      o.method == "semi_analytic_max_q" ? max_q_json(*o.semi_analytic_max_q, o.dry_mass_kg)
      : o.method == "semi_analytic"     ? semi_analytic_json(*o.semi_analytic, o.dry_mass_kg)
      : o.method == "indirect"          ? indirect_json(*o.indirect)
      : o.method == "shooting"          ? shooting_json(*o.shooting)
                                        : direct_json(*o.direct);
  if (o.method != "direct" && o.direct) {
    const double direct_apogee = o.direct->result.flight.apogee_m;
    j["direct_check"] = {
        {"segments", o.direct->settings.segments},
        {"apogee_m", direct_apogee},
        {"apogee_error_estimate_m", o.direct->apogee_error_estimate_m},
        {"gap_m", o.trajectory.apogee_m - direct_apogee},
        {"gap_relative", (o.trajectory.apogee_m - direct_apogee) / o.trajectory.apogee_m}};
  }
  if (o.fallback_reason)
    j["indirect_failure"] = *o.fallback_reason;
  j["loads"] = loads_json(o.loads);
  const auto warning = impulse_like(o.loads);
  j["flyable"] = !warning.has_value();
  if (warning)
    j["warning"] = *warning;
  if (!o.broken_limits.empty()) {
    j["broken_limits"] = o.broken_limits;
    std::string message = "the optimal program breaks these limits by more than 1e-5 relative";
    if (o.method == "direct")
      message +=
          " (the direct method constrains its RK4 nodes; see optimal.optimizer for how it "
          "converged)";
    const auto& broken = o.broken_limits;
    if (std::find(broken.begin(), broken.end(), "engine.max_thrust_to_weight") != broken.end())
      message +=
          "; the thrust bound holds the mass flow at T_max / c(0), and with a nozzle c, "
          "and the thrust, rise with altitude";
    j["limits_message"] = std::move(message);
  }
  return j;
}

ordered_json optimum_json(const Case& c, const CaseResult& r) {
  ordered_json j;
  j["case"] = c.index;
  j["parameters"] = parameters_json(c);
  j["status"] = "ok";
  j["derived"] = derived_json(c.spec, r.models);
  // The fraction of the optimal apogee, when the optimal program was computed.
  const double h_opt =
      r.optimal ? r.optimal->trajectory.apogee_m : std::numeric_limits<double>::quiet_NaN();
  if (r.constant_q)
    j["constant_q"] = infeasible(*r.constant_q) ? infeasible_json(*r.constant_q, "q_m_s")
                                                : constant_q_json(*r.constant_q, h_opt);
  if (r.constant_mdot)
    j["constant_mdot"] =
        infeasible(*r.constant_mdot)
            ? infeasible_json(*r.constant_mdot, "mass_flow_kg_s")
            : constant_mdot_json(*r.constant_mdot, r.thrust_to_weight_at_launch, h_opt);
  if (r.optimal)
    j["optimal"] = optimal_json(*r.optimal);
  if (r.thrust_curve)
    j["thrust_curve"] = thrust_curve_json(*r.thrust_curve, h_opt);
  return j;
}

ordered_json failed_case_json(const Case& c, const std::string& error) {
  ordered_json j;
  j["case"] = c.index;
  j["parameters"] = parameters_json(c);
  j["status"] = "failed";
  j["error"] = error;
  return j;
}

// ---- CSV of `apogee optimize` ----------------------------------------------------------------
namespace {

const char* const kCsvColumns[] = {"strategy",
                                   "q_m_s",
                                   "mass_flow_kg_s",
                                   "time_scale",
                                   "burnout_velocity_m_s",
                                   "burn_time_s",
                                   "burnout_altitude_m",
                                   "coast_altitude_m",
                                   "apogee_m",
                                   "apogee_time_s",
                                   "apogee_error_estimate_m",
                                   "search_evaluations",
                                   "on_bound",
                                   "search_status",
                                   "root_found",
                                   "root_evaluations",
                                   "root_burnout_velocity_m_s",
                                   "root_mass_flow_kg_s",
                                   "root_apogee_m",
                                   "apogee_flown_at_root_m",
                                   "status",
                                   "error"};

// The fields of one row after the trajectory, as text (empty: not given).
struct CsvTail {
  std::string error, evaluations, on_bound, status;
  std::string root_found, root_evaluations, root_v, root_mdot, root_apogee, flown;
};

CsvTail search_tail(const StrategyOptimum& s) {
  const ScalarOptimum& o = s.search.result;
  CsvTail t;
  t.error = format_number(s.apogee_error_estimate_m);
  t.evaluations = fmt::format("{}", o.evaluations);
  t.on_bound = o.on_bound() ? "true" : "false";
  t.status = csv_field(o.status);
  t.root_found = "not applicable";
  return t;
}

void put_root(CsvTail& t, const ScalarRoot& root) {
  t.root_found = root.found ? "true" : "false";
  t.root_evaluations = fmt::format("{}", root.evaluations);
}

CsvTail constant_q_tail(const StrategyOptimum& q) {
  CsvTail t = search_tail(q);
  if (const auto& k = q.constant_q_checks) {
    put_root(t, k->root);
    if (k->root.found) {
      t.root_v = format_number(k->root_trajectory->burnout_velocity_m_s);
      t.root_apogee = t.flown = format_number(k->root_trajectory->apogee_m);
    }
  }
  return t;
}

CsvTail constant_mdot_tail(const StrategyOptimum& f) {
  CsvTail t = search_tail(f);
  if (const auto& a = f.approximate) {
    put_root(t, a->root);
    if (!a->unavailable) {
      t.root_v = format_number(a->trajectory.burnout_velocity_m_s);
      t.root_mdot = format_number(a->mass_flow_kg_s);
      t.root_apogee = format_number(a->trajectory.apogee_m);
      t.flown = format_number(a->flown.apogee_m);
    }
  }
  return t;
}

// The optimal program: no search bound and no Eq. 19 root; the direct method's error estimate,
// evaluations and status where it gives them.
CsvTail optimal_tail(const OptimalProgram& o) {
  CsvTail t;
  if (o.apogee_error_estimate_m)
    t.error = format_number(*o.apogee_error_estimate_m);
  if (o.method == "indirect") {
    t.evaluations = fmt::format("{}", o.indirect->result.rhs_evaluations);
    t.status = "necessary conditions hold";
  } else if (o.method == "shooting") {
    t.evaluations = fmt::format("{}", o.shooting->result.flights);
    t.status = "switching times stationary";
  } else if (o.method == "direct") {
    t.evaluations = fmt::format("{}", o.direct->result.evaluations);
    t.status = csv_field(o.direct->result.status);
  }
  return t;
}

// The decision columns of a row: q, mass flow, time scale (one of them given).
struct CsvDecision {
  std::string q, mdot, time_scale;
};

// Appended field by field to one string: a sweep writes three rows a case.
std::string csv_row(const std::string& prefix, const char* strategy, const CsvDecision& x,
                    const Trajectory& tr, const CsvTail& t) {
  std::string row;
  row.reserve(384);
  auto field = [&row](const std::string& text) {
    row += text;
    row += ',';
  };
  field(prefix);
  row += strategy;
  row += ',';
  field(x.q);
  field(x.mdot);
  field(x.time_scale);
  for (double v : {tr.burnout_velocity_m_s, tr.burn_time_s, tr.burnout_altitude_m,
                   tr.coast_altitude_m, tr.apogee_m, tr.apogee_time_s()}) {
    append_number(row, v);
    row += ',';
  }
  for (const std::string* text :
       {&t.error, &t.evaluations, &t.on_bound, &t.status, &t.root_found, &t.root_evaluations,
        &t.root_v, &t.root_mdot, &t.root_apogee, &t.flown})
    field(*text);
  row += "ok,\n";
  return row;
}

}  // namespace

std::string optimum_csv_header(const Spec& spec) {
  std::string h = "case" + csv_parameter_names(spec);
  for (const char* c : kCsvColumns)
    h += fmt::format(",{}", c);
  return h + "\n";
}

std::string optimum_csv_rows(const Case& c, const CaseResult& r) {
  const std::string prefix = csv_prefix(c);
  std::string rows;
  // A strategy without a burn within the limits: its row empty but the status and the reason.
  auto infeasible_row = [&](const char* strategy, const StrategyOptimum& s) {
    return fmt::format("{},{}{},infeasible,{}\n", prefix, strategy,
                       std::string(std::size(kCsvColumns) - 3, ','),
                       csv_field(s.limited->infeasible));
  };
  if (const auto& q = r.constant_q)
    rows += infeasible(*q) ? infeasible_row("constant_q", *q)
                           : csv_row(prefix, "constant_q", {format_number(q->decision), "", ""},
                                     q->trajectory, constant_q_tail(*q));
  if (const auto& f = r.constant_mdot)
    rows += infeasible(*f) ? infeasible_row("constant_mdot", *f)
                           : csv_row(prefix, "constant_mdot", {"", format_number(f->decision), ""},
                                     f->trajectory, constant_mdot_tail(*f));
  if (const auto& o = r.optimal)
    rows += csv_row(prefix, "optimal", {}, o->trajectory, optimal_tail(*o));
  if (const auto& m = r.thrust_curve) {
    CsvTail as_is;
    as_is.error = format_number(m->apogee_error_estimate_m);
    rows += csv_row(prefix, "thrust_curve", {"", "", "1"}, m->as_is.trajectory, as_is);
    StrategyOptimum best;  // the search columns of the best time scale
    best.search = m->search;
    CsvTail tail = search_tail(best);
    tail.error.clear();
    tail.root_found.clear();
    rows += csv_row(prefix, "thrust_curve_best_time_scale",
                    {"", "", format_number(m->best_time_scale)}, m->best.trajectory, tail);
  }
  return rows;
}

std::string failed_case_csv_row(const Case& c, const std::string& error) {
  // Every column empty but the case, its parameters, status and error.
  const std::size_t empty = std::size(kCsvColumns) - 2;
  return csv_prefix(c) + std::string(empty, ',') + ",failed," + csv_field(error) + "\n";
}

// ---- `apogee simulate` -----------------------------------------------------------------------
namespace {

const char* const kSeriesColumns[] = {
    "t_s",    "mass_kg", "mass_flow_kg_s",      "thrust_N", "v_m_s", "h_m",
    "a_m_s2", "mach",    "dynamic_pressure_Pa", "drag_N"};

}  // namespace

std::string simulation_csv_header(const Spec& spec, const Simulation& first, bool summary) {
  std::string h = "case" + csv_parameter_names(spec) + ",strategy";
  if (summary) {
    return h +
           ",solution,q_m_s,mass_flow_kg_s,time_scale,burn_time_s,burnout_velocity_m_s,burnout_"
           "altitude_m,"
           "coast_altitude_m,apogee_m,apogee_time_s,status,error\n";
  }
  for (const char* c : kSeriesColumns)
    h += fmt::format(",{}", c);
  h += ",phase";
  for (const auto& e : first.series.extras)
    h += "," + csv_field(e.name);
  return h + ",status,error\n";
}

std::string simulation_csv_rows(const Case& c, Strategy strategy, const Simulation& sim,
                                bool summary) {
  const std::string prefix = fmt::format("{},{}", csv_prefix(c), strategy_id(strategy));
  std::string rows;
  if (summary) {
    const std::string q = sim.q_m_s ? format_number(*sim.q_m_s) : "";
    const std::string mdot = sim.mass_flow_kg_s ? format_number(*sim.mass_flow_kg_s) : "";
    const std::string scale = sim.time_scale ? format_number(*sim.time_scale) : "";
    for (const auto& [solution, t] : sim.summaries) {
      rows +=
          fmt::format("{},{},{},{},{},{},{},{},{},{},{},ok,\n", prefix, solution, q, mdot, scale,
                      format_number(t.burn_time_s), format_number(t.burnout_velocity_m_s),
                      format_number(t.burnout_altitude_m), format_number(t.coast_altitude_m),
                      format_number(t.apogee_m), format_number(t.apogee_time_s()));
    }
    return rows;
  }
  const TimeSeries& s = sim.series;
  for (std::size_t k = 0; k < s.size(); ++k) {
    rows += prefix;
    rows += fmt::format(",{},{},{},{},{},{}", format_number(s.t_s[k]), format_number(s.mass_kg[k]),
                        format_number(s.mass_flow_kg_s[k]), format_number(s.thrust_N[k]),
                        format_number(s.v_m_s[k]), format_number(s.h_m[k]));
    rows += fmt::format(",{},{},{},{},{}", format_number(s.a_m_s2[k]), number_or_empty(s.mach[k]),
                        format_number(s.dynamic_pressure_Pa[k]), format_number(s.drag_N[k]),
                        s.phase[k]);
    for (const auto& e : s.extras)
      rows += "," + number_or_empty(e.values[k]);
    rows += ",ok,\n";
  }
  return rows;
}

std::string failed_rows_csv(const Case& c, Strategy strategy, const std::string& header,
                            const std::string& error) {
  // Every column empty but the case, its parameters, the strategy, status and error: as many
  // as the header has between the strategy and the status.
  const auto columns = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1;
  const std::size_t before = 2 + c.parameters.size();  // case, parameters, strategy
  const std::size_t empty = columns - before - 2;
  return fmt::format("{},{}{},failed,{}\n", csv_prefix(c), strategy_id(strategy),
                     std::string(empty, ','), csv_field(error));
}

ordered_json simulation_json(const Case& c, Strategy strategy, const Simulation& sim,
                             bool summary) {
  ordered_json j = case_head(c, sim.models);
  j["strategy"] = strategy_id(strategy);
  if (sim.q_m_s)
    j["q_m_s"] = *sim.q_m_s;
  if (sim.mass_flow_kg_s)
    j["mass_flow_kg_s"] = *sim.mass_flow_kg_s;
  if (sim.time_scale)
    j["time_scale"] = *sim.time_scale;
  if (sim.optimal)
    j["optimal"] = optimal_json(*sim.optimal);
  ordered_json summaries = ordered_json::object();
  for (const auto& [solution, t] : sim.summaries)
    put_trajectory(summaries[solution], t);
  j["summary"] = std::move(summaries);
  if (summary)
    return j;
  const TimeSeries& s = sim.series;
  ordered_json series;
  series["t_s"] = s.t_s;
  series["mass_kg"] = s.mass_kg;
  series["mass_flow_kg_s"] = s.mass_flow_kg_s;
  series["thrust_N"] = s.thrust_N;
  series["v_m_s"] = s.v_m_s;
  series["h_m"] = s.h_m;
  series["a_m_s2"] = s.a_m_s2;
  auto with_nulls = [](const std::vector<double>& v) {
    ordered_json a = ordered_json::array();
    for (double x : v)
      a.push_back(number_or_null(x));
    return a;
  };
  series["mach"] = with_nulls(s.mach);
  series["dynamic_pressure_Pa"] = s.dynamic_pressure_Pa;
  series["drag_N"] = s.drag_N;
  series["phase"] = s.phase;
  for (const auto& e : s.extras)
    series[e.name] = with_nulls(e.values);
  j["series"] = std::move(series);
  return j;
}

// ---- `apogee curve` --------------------------------------------------------------------------
namespace {
const char* decision_key(Strategy s) {
  return s == Strategy::kConstantQ ? "q_m_s" : "mass_flow_kg_s";
}
}  // namespace

std::string curve_csv_header(const Spec& spec, Strategy strategy) {
  const bool cq = strategy == Strategy::kConstantQ;
  return fmt::format(
      "case{},strategy,phi_percent,{},burnout_velocity_m_s,apogee_m{},status,error\n",
      csv_parameter_names(spec), decision_key(strategy), cq ? "" : ",approximate_apogee_m");
}

std::string curve_csv_rows(const Case& c, Strategy strategy, const Curve& curve) {
  const bool cq = strategy == Strategy::kConstantQ;
  const std::string prefix = csv_prefix(c);
  auto field = [](const std::optional<double>& x) { return x ? format_number(*x) : std::string(); };
  std::string rows;
  for (const auto& p : curve.points) {
    rows += fmt::format("{},{},{},{},{},{}", prefix, strategy_id(strategy),
                        format_number(p.phi_percent), field(p.decision),
                        field(p.burnout_velocity_m_s), field(p.apogee_m));
    if (!cq)
      rows += "," + field(p.approximate_apogee_m);
    rows += ",ok,\n";
  }
  return rows;
}

ordered_json curve_json(const Case& c, Strategy strategy, const Curve& curve) {
  const bool cq = strategy == Strategy::kConstantQ;
  auto or_null = [](const std::optional<double>& x) {
    return x ? ordered_json(*x) : ordered_json(nullptr);
  };
  ordered_json j;
  j["case"] = c.index;
  j["parameters"] = parameters_json(c);
  j["status"] = "ok";
  j["strategy"] = strategy_id(strategy);
  j[cq ? "optimum_q_m_s" : "optimum_burnout_velocity_m_s"] = curve.optimum;
  ordered_json rows = ordered_json::array();
  for (const auto& p : curve.points) {
    ordered_json r;
    r["phi_percent"] = p.phi_percent;
    r[decision_key(strategy)] = or_null(p.decision);
    r["burnout_velocity_m_s"] = or_null(p.burnout_velocity_m_s);
    r["apogee_m"] = or_null(p.apogee_m);
    if (!cq)
      r["approximate_apogee_m"] = or_null(p.approximate_apogee_m);
    rows.push_back(std::move(r));
  }
  j["points"] = std::move(rows);
  return j;
}

}  // namespace apogee

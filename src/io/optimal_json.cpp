// The optimal program's own fields in JSON, by the method that found it (docs/theory/goddard.md).

#include "optimal_json.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "apogee/core/overloaded.hpp"

namespace apogee {

using nlohmann::ordered_json;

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

ordered_json optional_number(const std::optional<double>& x) {
  return x ? ordered_json(*x) : ordered_json(nullptr);
}

ordered_json semi_analytic_json(const GoddardResult& g, double dry_mass_kg) {
  ordered_json j;
  j["max_thrust_N"] = optional_number(g.max_thrust);
  j["boost_end_time_s"] = g.boost_end.t;
  j["boost_end_velocity_m_s"] = g.boost_end.v;
  j["boost_end_mass_kg"] = g.boost_end.m;
  j["boost_end_altitude_m"] = g.boost_end.h;
  j["impulse_propellant_kg"] = g.impulse_mass;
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
  j["max_dynamic_pressure_Pa"] = q.q_max_Pa;
  j["limit_velocity_m_s"] = q.v_limit_m_s;
  j["impulse_propellant_kg"] = q.impulse_mass;
  j["max_q_end_time_s"] = q.boundary_end_t;
  j["max_q_end_altitude_m"] = q.boundary_end_h;
  j["max_q_propellant_kg"] = q.boundary_start_m - q.boundary_end_m;
  j["singular_arc"] = q.has_arc;
  if (q.has_arc)
    j["arc_propellant_kg"] = q.boundary_end_m - dry_mass_kg;
  return j;
}

ordered_json direct_json(const GeneralDirectOptimum& o) {
  const DirectResult& d = o.result;
  ordered_json j;
  j["segments"] = o.settings.segments;
  j["max_thrust_N"] = optional_number(o.max_thrust);
  j["max_mass_flow_kg_s"] = optional_number(o.max_mass_flow);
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
  j["max_thrust_N"] = optional_number(o.max_thrust);
  j["max_mass_flow_kg_s"] = optional_number(o.max_mass_flow);
  j["boost_end_time_s"] = r.boost_end_time;
  j["boost_end_velocity_m_s"] = r.boost_end[kVelocity];
  j["boost_end_mass_kg"] = r.boost_end[kMass];
  j["boost_end_altitude_m"] = r.boost_end[kAltitude];
  j["impulse_propellant_kg"] = r.impulse_mass;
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
  j["start"] = o.start;
  j["max_thrust_N"] = optional_number(o.max_thrust);
  j["max_mass_flow_kg_s"] = optional_number(o.max_mass_flow);
  j["impulse_propellant_kg"] = r.program.impulse_mass;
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

}  // namespace

std::string structure_of(const OptimalProgram& o) {
  return std::visit(
      Overloaded{[](const GoddardResult& g) { return std::string(structure_id(g.structure)); },
                 [](const GoddardMaxQ& q) {
                   return std::string(q.has_arc ? "impulse_max_q_arc_coast"
                                                : "impulse_max_q_coast");
                 },
                 [](const GeneralIndirectOptimum& i) { return i.result.structure; },
                 [](const GeneralShootingOptimum& s) { return s.result.program.structure; },
                 [](const GeneralDirectOptimum& d) { return direct_structure(d.result.arcs); }},
      o.solution);
}

ordered_json method_json(const OptimalProgram& o) {
  const double m_r = o.dry_mass_kg;
  return std::visit(Overloaded{[&](const GoddardResult& g) { return semi_analytic_json(g, m_r); },
                               [&](const GoddardMaxQ& q) { return max_q_json(q, m_r); },
                               [](const GeneralIndirectOptimum& i) { return indirect_json(i); },
                               [](const GeneralShootingOptimum& s) { return shooting_json(s); },
                               [](const GeneralDirectOptimum& d) { return direct_json(d); }},
                    o.solution);
}

ordered_json direct_check_json(const OptimalProgram& o) {
  if (!o.direct_check)
    return nullptr;
  const double direct_apogee = o.direct_check->result.flight.apogee_m;
  return {{"segments", o.direct_check->settings.segments},
          {"apogee_m", direct_apogee},
          {"apogee_error_estimate_m", o.direct_check->apogee_error_estimate_m},
          {"gap_m", o.trajectory.apogee_m - direct_apogee},
          {"gap_relative", (o.trajectory.apogee_m - direct_apogee) / o.trajectory.apogee_m}};
}

long long method_evaluations(const OptimalProgram& o) {
  return std::visit(
      Overloaded{
          [](const GoddardResult&) { return 0LL; }, [](const GoddardMaxQ&) { return 0LL; },
          [](const GeneralIndirectOptimum& i) {
            return static_cast<long long>(i.result.rhs_evaluations);
          },
          [](const GeneralShootingOptimum& s) { return static_cast<long long>(s.result.flights); },
          [](const GeneralDirectOptimum& d) {
            return static_cast<long long>(d.result.evaluations);
          }},
      o.solution);
}

std::string_view method_status(const OptimalProgram& o) {
  return std::visit(
      Overloaded{[](const GoddardResult&) { return std::string_view(); },
                 [](const GoddardMaxQ&) { return std::string_view(); },
                 [](const GeneralIndirectOptimum&) {
                   return std::string_view("necessary conditions hold");
                 },
                 [](const GeneralShootingOptimum&) {
                   return std::string_view("switching times stationary");
                 },
                 [](const GeneralDirectOptimum& d) { return std::string_view(d.result.status); }},
      o.solution);
}

std::string limits_message(const OptimalProgram& o) {
  if (o.broken_limits.empty())
    return {};
  std::string message = "the optimal program breaks these limits by more than 1e-5 relative";
  if (o.as<GeneralDirectOptimum>())
    message +=
        " (the direct method constrains its RK4 nodes; see optimal.optimizer for how it "
        "converged)";
  const auto& broken = o.broken_limits;
  if (std::find(broken.begin(), broken.end(), "engine.max_thrust_to_weight") != broken.end())
    message +=
        "; the thrust bound holds the mass flow at T_max / c(0), and with a nozzle c, "
        "and the thrust, rise with altitude";
  return message;
}

}  // namespace apogee

// What `apogee optimize` prints, described once (kFields): each field's JSON path, CSV column,
// unit and doc, and how its value is read from a row of one strategy's results.

#include <algorithm>

#include "apogee/core/units.hpp"
#include "apogee/io/optimize_output.hpp"
#include "optimal_json.hpp"
#include "optimize_parts.hpp"

namespace apogee {

using nlohmann::ordered_json;
using Row = OptimizeRow;

namespace optimize_parts {
namespace {

// ---- the fields' values --------------------------------------------------------------------

// The row's decision when its strategy decides by `kind`.
Cell decision(const Row& r, DecisionKind kind) {
  if (info(r.strategy).decision != kind || !r.trajectory)
    return Cell::absent();
  if (r.simple)
    return Cell::of(r.simple->decision);
  if (r.motor)
    return Cell::of(r.best ? r.motor->best_time_scale : 1.0);
  return Cell::absent();
}

template <class Get>
Cell trajectory_cell(const Row& r, Get get) {
  return r.trajectory ? Cell::of(get(*r.trajectory)) : Cell::absent();
}

// A quantity of the row's flight in the launch plane; absent where it flew straight up.
Cell plane_cell(const Row& r, double PlaneFlight::*quantity) {
  return r.trajectory && r.plane ? Cell::of(r.plane->*quantity) : Cell::absent();
}

// A peak load: null where unknown (an impulse's thrust and acceleration, the Mach number
// without a speed of sound).
template <class Get>
Cell loads_cell(const Row& r, Get get) {
  return r.loads ? Cell::nullable(get(*r.loads)) : Cell::absent();
}

Cell error_estimate(const Row& r) {
  if (r.simple && r.trajectory)
    return Cell::of(r.simple->apogee_error_estimate_m);
  if (r.optimal)
    return Cell::maybe(r.optimal->apogee_error_estimate_m);
  if (r.motor && !r.best)
    return Cell::of(r.motor->apogee_error_estimate_m);
  return Cell::absent();
}

// No fraction of an optimal apogee of 0 m (a rocket that cannot climb: 0 / 0), nor of none.
Cell fraction_of_optimal(const Row& r) {
  if (!r.trajectory || !(r.optimal_apogee_m > 0.0))
    return Cell::absent();
  return Cell::of(r.trajectory->apogee_m / r.optimal_apogee_m);
}

// The one-dimensional search of the row (simple strategies, the motor's best time scale).
const SearchSummary* search_of(const Row& r) {
  if (r.simple && r.trajectory)
    return &r.simple->search;
  if (r.motor && r.best)
    return &r.motor->search;
  return nullptr;
}

Cell search_evaluations(const Row& r) {
  if (const SearchSummary* s = search_of(r))
    return Cell::of_count(s->result.evaluations);
  if (r.optimal && !method_status(*r.optimal).empty())
    return Cell::of_count(method_evaluations(*r.optimal));
  return Cell::absent();
}

Cell search_status(const Row& r) {
  if (const SearchSummary* s = search_of(r))
    return Cell::of_text(s->result.status);
  if (r.optimal && !method_status(*r.optimal).empty())
    return Cell::of_text(method_status(*r.optimal));
  return Cell::absent();
}

template <class Get>
Cell search_cell(const Row& r, Get get) {
  const SearchSummary* s = search_of(r);
  return s ? get(*s) : Cell::absent();
}

Cell search_message(const Row& r) {
  const SearchSummary* s = search_of(r);
  if (!s || !s->result.on_bound())
    return Cell::absent();
  return Cell::of_text(s->result.at_lower_bound
                           ? "the optimum sits on the lower bound: the true optimum may lie "
                             "outside the search interval"
                           : "the optimum sits on the upper bound: the true optimum may lie "
                             "outside the search interval");
}

// ---- the paper's checks: the root of Eq. 19 (CSV summary columns) ---------------------------

const ScalarRoot* root_of(const Row& r) {
  if (const auto* k = q_checks(r))
    return &k->root;
  if (const auto* a = approximate(r))
    return &a->root;
  return nullptr;
}

Cell root_found(const Row& r) {
  if (const ScalarRoot* root = root_of(r))
    return Cell::of_flag(root->found);
  if (r.simple && r.trajectory)
    return Cell::of_text("not applicable");
  return Cell::absent();
}

// The root's trajectory (constant q) or the approximate model's optimum (constant flow).
const Trajectory* root_trajectory(const Row& r) {
  if (const auto* k = q_checks(r))
    return k->root.found ? &*k->root_trajectory : nullptr;
  if (const auto* a = approximate(r))
    return a->unavailable ? nullptr : &a->trajectory;
  return nullptr;
}

Cell flown_at_root(const Row& r) {
  if (const auto* a = approximate(r))
    return a->unavailable ? Cell::absent() : Cell::of(a->flown.apogee_m);
  const Trajectory* t = root_trajectory(r);
  return t ? Cell::of(t->apogee_m) : Cell::absent();
}

// The motor at its best time scale as a block of its as-is row.
ordered_json best_time_scale_json(const Row& r) {
  if (!r.motor || r.best)
    return nullptr;
  return row_json(motor_row(r, *r.motor, true));
}

ordered_json text_or_null(const std::string& s) {
  return s.empty() ? ordered_json(nullptr) : ordered_json(s);
}

// ---- the description -------------------------------------------------------------------------

constexpr const char* kPaperChecksWhy =
    "JSON only: the paper's second method in full (docs/theory/derivation.md); the CSV summarises "
    "its "
    "root in the root_* columns";

const Field<Row> kFields[] = {
    {.csv = "status",
     .json = "status",
     .doc = "ok, infeasible (no burn keeps within the limits) "
            "or failed (error says why)",
     .get = [](const Row& r) { return Cell::of_text(to_string(r.status)); }},
    {.csv = "q_m_s",
     .json = "q_m_s",
     .unit = "m/s",
     .doc = "q of the constant q burn",
     .get = [](const Row& r) { return decision(r, DecisionKind::kQ); }},
    {.csv = "mass_flow_kg_s",
     .json = "mass_flow_kg_s",
     .unit = "kg/s",
     .doc = "the constant mass flow",
     .get = [](const Row& r) { return decision(r, DecisionKind::kMassFlow); }},
    {.csv = "time_scale",
     .json = "time_scale",
     .doc = "the motor's time scale s of T(t / s) / s",
     .get = [](const Row& r) { return decision(r, DecisionKind::kTimeScale); }},
    {.csv = "method",
     .json = "method",
     .doc = "how the optimal program was found: semi_analytic, semi_analytic_max_q, indirect, "
            "shooting or direct",
     .get =
         [](const Row& r) {
           return r.optimal ? Cell::of_text(method_id(r.optimal->solution)) : Cell::absent();
         }},
    {.csv = "structure",
     .json = "structure",
     .doc = "the optimal program's phases, in order",
     .get = [](const Row& r) { return r.optimal ? Cell::of_text(r.structure) : Cell::absent(); }},
    {.csv = "motor",
     .json = "motor",
     .doc = "the motor's name (engine.thrust_curve), in both of its rows",
     .get =
         [](const Row& r) {
           return r.motor ? Cell::of_text(r.motor->motor.name) : Cell::absent();
         }},
    {.csv = "motor_file",
     .json = "motor_file",
     .doc = "the motor's file as read (engine.thrust_curve, relative to the spec's folder when "
            "the spec gives it), in both of its rows",
     .get =
         [](const Row& r) {
           return r.motor ? Cell::of_text(r.motor->motor.file) : Cell::absent();
         }},
    {.csv = "liftoff_time_s",
     .json = "liftoff_time_s",
     .unit = "s",
     .doc = "when the motor's thrust first exceeds the weight",
     .get =
         [](const Row& r) {
           if (!r.motor)
             return Cell::absent();
           return Cell::of(r.best ? r.motor->best.liftoff_time_s : r.motor->as_is.liftoff_time_s);
         }},
    {.csv = "burnout_velocity_m_s",
     .json = "burnout_velocity_m_s",
     .unit = "m/s",
     .doc = "velocity at burnout",
     .get =
         [](const Row& r) {
           return trajectory_cell(r, [](const Trajectory& t) { return t.burnout_velocity_m_s; });
         }},
    {.csv = "burn_time_s",
     .json = "burn_time_s",
     .unit = "s",
     .doc = "duration of the burn",
     .get =
         [](const Row& r) {
           return trajectory_cell(r, [](const Trajectory& t) { return t.burn_time_s; });
         }},
    {.csv = "burnout_altitude_m",
     .json = "burnout_altitude_m",
     .unit = "m",
     .doc = "altitude at burnout, above the launch site",
     .get =
         [](const Row& r) {
           return trajectory_cell(r, [](const Trajectory& t) { return t.burnout_altitude_m; });
         }},
    {.csv = "coast_altitude_m",
     .json = "coast_altitude_m",
     .unit = "m",
     .doc = "altitude gained in the coast",
     .get =
         [](const Row& r) {
           return trajectory_cell(r, [](const Trajectory& t) { return t.coast_altitude_m; });
         }},
    {.csv = "apogee_m",
     .json = "apogee_m",
     .unit = "m",
     .doc = "apogee above the launch site",
     .get =
         [](const Row& r) {
           return trajectory_cell(r, [](const Trajectory& t) { return t.apogee_m; });
         }},
    {.csv = "apogee_above_sea_level_m",
     .json = "apogee_above_sea_level_m",
     .unit = "m",
     .doc = "apogee above sea level, where the launch site is not at sea level "
            "(atmosphere.launch_altitude_m)",
     .get =
         [](const Row& r) {
           return r.trajectory && r.launch_altitude_m != 0.0
                      ? Cell::of(r.trajectory->apogee_m + r.launch_altitude_m)
                      : Cell::absent();
         }},
    {.csv = "apogee_time_s",
     .json = "apogee_time_s",
     .unit = "s",
     .doc = "time of the apogee",
     .get =
         [](const Row& r) {
           return trajectory_cell(r, [](const Trajectory& t) { return t.apogee_time_s(); });
         }},
    {.csv = "downrange_at_apogee_m",
     .json = "downrange_at_apogee_m",
     .unit = "m",
     .doc = "from an inclined rail or in wind: the distance downrange (the way the rail leans) at "
            "the apogee (docs/theory/plane.md)",
     .get = [](const Row& r) { return plane_cell(r, &PlaneFlight::downrange_at_apogee_m); },
     .flags = kPlaneOnly},
    {.csv = "rail_exit_velocity_m_s",
     .json = "rail_exit_velocity_m_s",
     .unit = "m/s",
     .doc = "the speed at the rail's end (the rule of thumb for a stable flight: 30 m/s)",
     .get = [](const Row& r) { return plane_cell(r, &PlaneFlight::rail_exit_velocity_m_s); },
     .flags = kPlaneOnly},
    {.csv = "rail_exit_time_s",
     .json = "rail_exit_time_s",
     .unit = "s",
     .doc = "when the rocket leaves the rail (its lift-off without one)",
     .get = [](const Row& r) { return plane_cell(r, &PlaneFlight::rail_exit_time_s); },
     .flags = kPlaneOnly},
    {.csv = "max_angle_of_attack_deg",
     .json = "max_angle_of_attack_deg",
     .unit = "deg",
     .doc = "the largest angle between the body axis and the air-relative velocity from the rail's "
            "end to the apogee (over the integrator's steps)",
     .get = [](const Row& r) { return plane_cell(r, &PlaneFlight::max_angle_of_attack_deg); },
     .flags = kPlaneOnly},
    {.csv = "flight_path_angle_at_burnout_deg",
     .json = "flight_path_angle_at_burnout_deg",
     .unit = "deg",
     .doc = "the velocity's angle from the horizontal at burnout",
     .get =
         [](const Row& r) { return plane_cell(r, &PlaneFlight::flight_path_angle_at_burnout_deg); },
     .flags = kPlaneOnly},
    {.csv = "impact_range_m",
     .json = "impact_range_m",
     .unit = "m",
     .doc = "downrange where the ballistic fall after the apogee meets the ground (no recovery "
            "device)",
     .get = [](const Row& r) { return plane_cell(r, &PlaneFlight::impact_range_m); },
     .flags = kPlaneOnly},
    {.csv = "impact_time_s",
     .json = "impact_time_s",
     .unit = "s",
     .doc = "when it meets the ground",
     .get = [](const Row& r) { return plane_cell(r, &PlaneFlight::impact_time_s); },
     .flags = kPlaneOnly},
    {.csv = "apogee_error_estimate_m",
     .json = "apogee_error_estimate_m",
     .unit = "m",
     .doc = "the apogee's numerical error: Richardson (implicit scheme), 20 against 30 nodes "
            "(quadrature) or the run at tolerances / 100 (integrators)",
     .get = error_estimate},
    {.csv = "apogee_extrapolated_m",
     .json = "apogee_extrapolated_m",
     .unit = "m",
     .doc = "the Richardson-extrapolated apogee, where known",
     .get =
         [](const Row& r) {
           return r.simple && r.trajectory ? Cell::maybe(r.simple->apogee_extrapolated_m)
                                           : Cell::absent();
         }},
    {.csv = "apogee_gain_m",
     .json = "apogee_gain_m",
     .unit = "m",
     .doc = "the motor's best time scale: apogee above the motor as it is",
     .get =
         [](const Row& r) {
           return r.motor && r.best ? Cell::of(r.motor->best.trajectory.apogee_m -
                                               r.motor->as_is.trajectory.apogee_m)
                                    : Cell::absent();
         }},
    {.csv = "apogee_fraction_of_optimal",
     .json = "apogee_fraction_of_optimal",
     .doc = "apogee over the optimal program's (when computed)",
     .get = fraction_of_optimal},
    {.csv = "thrust_to_weight_at_launch",
     .json = "thrust_to_weight_at_launch",
     .doc = "constant flow: thrust over weight at launch",
     .get =
         [](const Row& r) {
           return r.simple && r.trajectory ? Cell::maybe(r.simple->thrust_to_weight_at_launch)
                                           : Cell::absent();
         }},
    {.csv = "search_status",
     .json = "search.status",
     .doc = "how the search ended (NLopt's result in words; the optimal program's method's)",
     .get = search_status,
     .flags = kBookkeeping},
    {.csv = "search_nlopt_code",
     .json = "search.nlopt_code",
     .doc = "NLopt's result code",
     .get =
         [](const Row& r) {
           return search_cell(
               r, [](const SearchSummary& s) { return Cell::of_count(s.result.nlopt_code); });
         },
     .flags = kBookkeeping},
    {.csv = "search_evaluations",
     .json = "search.evaluations",
     .doc = "flights the search computed (the optimal program: its method's)",
     .get = search_evaluations,
     .flags = kBookkeeping},
    {.csv = "search_lower_bound",
     .json = "search.lower_bound_{unit}",
     .unit = "the decision's",
     .doc = "the search's lower bound",
     .get =
         [](const Row& r) {
           return search_cell(r, [](const SearchSummary& s) { return Cell::of(s.lo); });
         }},
    {.csv = "search_upper_bound",
     .json = "search.upper_bound_{unit}",
     .unit = "the decision's",
     .doc = "the search's upper bound",
     .get =
         [](const Row& r) {
           return search_cell(r, [](const SearchSummary& s) { return Cell::of(s.hi); });
         }},
    {.csv = "on_bound",
     .json = "search.on_bound",
     .doc = "the optimum sits on a search bound: the true one may lie outside",
     .get =
         [](const Row& r) {
           return search_cell(
               r, [](const SearchSummary& s) { return Cell::of_flag(s.result.on_bound()); });
         }},
    {.csv = nullptr,
     .json = "search.message",
     .doc = "JSON only: the on_bound warning in words",
     .get = search_message},
    {.csv = "max_thrust_N",
     .json = "loads.max_thrust_N",
     .unit = "N",
     .doc = "peak thrust (null: an impulse's)",
     .get =
         [](const Row& r) {
           return loads_cell(r, [](const FlightLoads& l) { return l.thrust_N.value; });
         }},
    {.csv = nullptr,
     .json = "loads.max_thrust_time_s",
     .unit = "s",
     .doc = "when the thrust peaks; JSON only: the CSV has the peaks",
     .get =
         [](const Row& r) {
           return loads_cell(r, [](const FlightLoads& l) { return l.thrust_N.time_s; });
         }},
    {.csv = nullptr,
     .json = "loads.max_acceleration_m_s2",
     .unit = "m/s^2",
     .doc = "peak sensed axial acceleration (T - D) / m; JSON only: the CSV has it in g",
     .get =
         [](const Row& r) {
           return loads_cell(r, [](const FlightLoads& l) { return l.acceleration_m_s2.value; });
         }},
    {.csv = nullptr,
     .json = "loads.max_acceleration_time_s",
     .unit = "s",
     .doc = "when the acceleration peaks; JSON only: the CSV has the peaks",
     .get =
         [](const Row& r) {
           return loads_cell(r, [](const FlightLoads& l) { return l.acceleration_m_s2.time_s; });
         }},
    {.csv = "max_acceleration_g",
     .json = "loads.max_acceleration_g",
     .unit = "g",
     .doc = "peak sensed axial acceleration in standard gravities (null: an impulse's)",
     .get =
         [](const Row& r) {
           return loads_cell(r, [](const FlightLoads& l) {
             return l.acceleration_m_s2.value / units::kStandardGravity;
           });
         }},
    {.csv = "max_dynamic_pressure_Pa",
     .json = "loads.max_dynamic_pressure_Pa",
     .unit = "Pa",
     .doc = "peak dynamic pressure 1/2 rho v^2",
     .get =
         [](const Row& r) {
           return loads_cell(r, [](const FlightLoads& l) { return l.dynamic_pressure_Pa.value; });
         }},
    {.csv = nullptr,
     .json = "loads.max_dynamic_pressure_time_s",
     .unit = "s",
     .doc = "when the dynamic pressure peaks (max-q); JSON only: the CSV has the peaks",
     .get =
         [](const Row& r) {
           return loads_cell(r, [](const FlightLoads& l) { return l.dynamic_pressure_Pa.time_s; });
         }},
    {.csv = "max_mach",
     .json = "loads.max_mach",
     .unit = "",
     .doc = "peak Mach number (null: no speed of sound)",
     .get =
         [](const Row& r) {
           return loads_cell(r, [](const FlightLoads& l) { return l.mach.value; });
         }},
    {.csv = nullptr,
     .json = "loads.max_mach_time_s",
     .unit = "s",
     .doc = "when the Mach number peaks; JSON only: the CSV has the peaks",
     .get =
         [](const Row& r) {
           return loads_cell(r, [](const FlightLoads& l) { return l.mach.time_s; });
         }},
    {.csv = nullptr,
     .json = "loads.impulse",
     .doc = "present when true: the burn starts with an impulse; JSON only: flyable says so in CSV",
     .get =
         [](const Row& r) {
           return r.loads && r.loads->impulse ? Cell::of_flag(true) : Cell::absent();
         }},
    {.csv = "flyable",
     .json = "flyable",
     .doc = "false for an impulse-like burn (an impulse, a peak above 100 g, a phase under 1 ms)",
     .get =
         [](const Row& r) {
           return r.loads ? Cell::of_flag(!r.warning.has_value()) : Cell::absent();
         }},
    {.csv = "warning",
     .json = "warning",
     .doc = "why the burn is not flyable",
     .get = [](const Row& r) { return r.warning ? Cell::of_text(*r.warning) : Cell::absent(); }},
    {.csv = "limits_active",
     .json = "limits_active",
     .doc = "the spec's limits that bind the burn (it flies on them); ';'-joined in CSV",
     .get = [](const Row& r) { return r.loads ? Cell::of_list(r.active) : Cell::absent(); }},
    {.csv = "broken_limits",
     .json = "broken_limits",
     .doc = "the spec's limits the flight breaks by more than 1e-5; ';'-joined in CSV",
     .get = [](const Row& r) { return r.broken ? Cell::of_list(*r.broken) : Cell::absent(); }},
    {.csv = nullptr,
     .json = "limits",
     .doc = "JSON only: under limits, the binding limit and the unconstrained optimum beside the "
            "row's (the CSV row is the answer)",
     .block = limits_json},
    {.csv = nullptr,
     .json = "limits_message",
     .doc = "JSON only: why the optimal program breaks its broken_limits, in words",
     .block =
         [](const Row& r) {
           return r.optimal ? text_or_null(limits_message(*r.optimal)) : ordered_json(nullptr);
         }},
    {.csv = nullptr,
     .json = "method_fields",
     .doc = "JSON only: the optimal method's own solution (boost, arcs, phases, conditions, the "
            "Newton iteration or the direct program; docs/theory/goddard.md): no one row holds it",
     .block =
         [](const Row& r) { return r.optimal ? method_json(*r.optimal) : ordered_json(nullptr); },
     .flags = kMergeBlock},
    {.csv = nullptr,
     .json = "direct_check",
     .doc = "JSON only: the direct method run beside the result as its check (bookkeeping)",
     .block =
         [](const Row& r) {
           return r.optimal ? direct_check_json(*r.optimal) : ordered_json(nullptr);
         },
     .flags = kBookkeeping},
    {.csv = nullptr,
     .json = "indirect_failure",
     .doc = "JSON only: why a method other than the indirect one gives the result, in words",
     .block =
         [](const Row& r) {
           return r.optimal && r.optimal->fallback_reason
                      ? ordered_json(*r.optimal->fallback_reason)
                      : ordered_json(nullptr);
         }},
    {.csv = nullptr,
     .json = "motor",
     .doc = "JSON only: the motor's data (impulse, masses, Isp, burn time, peak and mean thrust), "
            "the same in every row of the case",
     .block = motor_json,
     .flags = kMergeBlock},
    {.csv = nullptr,
     .json = "best_limit",
     .doc = "JSON only: the limit that binds the motor's best time scale and the unconstrained "
            "scale (limits_active names it in CSV)",
     .block = best_limit_json,
     .flags = kMergeBlock},
    {.csv = nullptr,
     .json = "stationarity_root",
     .doc = kPaperChecksWhy,
     .block = stationarity_root_json},
    {.csv = nullptr,
     .json = "implicit_scheme",
     .doc = kPaperChecksWhy,
     .block = implicit_scheme_json},
    {.csv = nullptr, .json = "approximate", .doc = kPaperChecksWhy, .block = approximate_json},
    {.csv = "root_found",
     .json = nullptr,
     .doc = "CSV only: whether the Eq. 19 root was found (stationarity_root.found, "
            "approximate.stationarity_root.found in JSON)",
     .get = root_found},
    {.csv = "root_evaluations",
     .json = nullptr,
     .doc = "CSV only: evaluations of the root search (the JSON's stationarity_root.evaluations)",
     .get =
         [](const Row& r) {
           const ScalarRoot* root = root_of(r);
           return root ? Cell::of_count(root->evaluations) : Cell::absent();
         },
     .flags = kBookkeeping},
    {.csv = "root_burnout_velocity_m_s",
     .json = nullptr,
     .unit = "m/s",
     .doc = "CSV only: burnout velocity at the Eq. 19 root (constant q) or at the approximate "
            "model's optimum (constant flow)",
     .get =
         [](const Row& r) {
           const Trajectory* t = root_trajectory(r);
           return t ? Cell::of(t->burnout_velocity_m_s) : Cell::absent();
         }},
    {.csv = "root_mass_flow_kg_s",
     .json = nullptr,
     .unit = "kg/s",
     .doc = "CSV only: the approximate model's optimal mass flow (approximate.mass_flow_kg_s)",
     .get =
         [](const Row& r) {
           const auto* a = approximate(r);
           return a && !a->unavailable ? Cell::of(a->mass_flow_kg_s) : Cell::absent();
         }},
    {.csv = "root_apogee_m",
     .json = nullptr,
     .unit = "m",
     .doc = "CSV only: apogee at the Eq. 19 root (constant q; the approximate model's own for "
            "constant flow)",
     .get =
         [](const Row& r) {
           const Trajectory* t = root_trajectory(r);
           return t ? Cell::of(t->apogee_m) : Cell::absent();
         }},
    {.csv = "apogee_flown_at_root_m",
     .json = nullptr,
     .unit = "m",
     .doc = "CSV only: the real flight at the root's decision (approximate."
            "flown_with_implicit_scheme.apogee_m for constant flow)",
     .get = flown_at_root},
    {.csv = nullptr,
     .json = "best_time_scale",
     .doc = "JSON only: the motor at its best time scale, with the fields of a row (its CSV row "
            "is the strategy's best-time-scale row)",
     .block = best_time_scale_json},
    {.csv = "error",
     .json = "error",
     .doc = "why the strategy failed or is infeasible",
     .get = [](const Row& r) { return r.error.empty() ? Cell::absent() : Cell::of_text(r.error); }},
};

}  // namespace

ordered_json row_json(const Row& r) {
  const char* unit = info(r.strategy).unit_suffix;
  return fields_json(optimize_fields(), r, unit ? unit : "");
}

}  // namespace optimize_parts

std::span<const Field<Row>> optimize_fields() {
  return optimize_parts::kFields;
}

std::vector<std::string> optimize_bookkeeping() {
  std::vector<std::string> out;
  add_bookkeeping(out, optimize_fields());
  // Inside the JSON-only blocks: the optimal methods' iterations and residuals, and the
  // paper's checks' gaps at round-off.
  for (const char* path :
       {"evaluations", "nlopt_code", "optimizer", "newton.iterations", "newton.flights",
        "newton.status", "surface_residual_max", "mach_hold_residual_max", "legendre_clebsch_min",
        "arc_switching_max", "full_thrust_switching_min", "coast_switching_max", "hamiltonian_max",
        "apogee_costate", "stationarity_root.relative_gap_q", "stationarity_root.apogee_gap_m"}) {
    if (std::find(out.begin(), out.end(), path) == out.end())
      out.emplace_back(path);
  }
  return out;
}

}  // namespace apogee

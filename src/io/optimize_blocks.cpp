// The JSON-only blocks of an `apogee optimize` row: the paper's checks in full (the root of
// Eq. 19, the implicit scheme, the approximate model), a simple strategy's unconstrained optimum
// under limits, and the motor's data and the limit that binds its best time scale.

#include <utility>

#include "apogee/core/units.hpp"
#include "apogee/io/optimize_output.hpp"
#include "optimize_parts.hpp"

namespace apogee::optimize_parts {

using nlohmann::ordered_json;
using Row = OptimizeRow;

const ConstantQChecks* q_checks(const Row& r) {
  return r.simple && r.trajectory && r.simple->constant_q_checks ? &*r.simple->constant_q_checks
                                                                 : nullptr;
}
const ApproximateFlowCheck* approximate(const Row& r) {
  return r.simple && r.trajectory && r.simple->approximate ? &*r.simple->approximate : nullptr;
}

namespace {

ordered_json trajectory_json(const Trajectory& t) {
  return {{"burnout_velocity_m_s", t.burnout_velocity_m_s},
          {"burn_time_s", t.burn_time_s},
          {"burnout_altitude_m", t.burnout_altitude_m},
          {"coast_altitude_m", t.coast_altitude_m},
          {"apogee_m", t.apogee_m},
          {"apogee_time_s", t.apogee_time_s()}};
}

ordered_json with(ordered_json a, const ordered_json& b) {
  for (const auto& [k, v] : b.items())
    a[k] = v;
  return a;
}

// A block of a constant-q row's checks, `block(checks)`: null for another row or one that
// did not fly, "not applicable" where the checks were not run.
template <class Block>
ordered_json constant_q_block(const Row& r, Block block) {
  if (!r.simple || !r.trajectory || r.strategy != Strategy::kConstantQ)
    return nullptr;
  const ConstantQChecks* k = q_checks(r);
  if (!k)
    return {{"applicable", false}, {"message", kNotApplicable}};
  return block(*k);
}

ordered_json root_json(const ScalarRoot& root) {
  ordered_json j = {{"found", root.found}, {"evaluations", root.evaluations}};
  if (!root.found)
    j["message"] = root.message;
  return j;
}

ordered_json loads_json(const FlightLoads& l) {
  auto n = [](double x) { return cell_json(Cell::nullable(x)); };
  ordered_json j = {{"max_thrust_N", n(l.thrust_N.value)},
                    {"max_thrust_time_s", n(l.thrust_N.time_s)},
                    {"max_acceleration_m_s2", n(l.acceleration_m_s2.value)},
                    {"max_acceleration_time_s", n(l.acceleration_m_s2.time_s)},
                    {"max_acceleration_g", n(l.acceleration_m_s2.value / units::kStandardGravity)},
                    {"max_dynamic_pressure_Pa", n(l.dynamic_pressure_Pa.value)},
                    {"max_dynamic_pressure_time_s", n(l.dynamic_pressure_Pa.time_s)},
                    {"max_mach", n(l.mach.value)},
                    {"max_mach_time_s", n(l.mach.time_s)}};
  if (l.impulse)
    j["impulse"] = true;
  return j;
}

}  // namespace

ordered_json stationarity_root_json(const Row& r) {
  return constant_q_block(r, [&r](const ConstantQChecks& k) {
    ordered_json j = root_json(k.root);
    if (k.root.found) {
      j["q_m_s"] = k.root.x;
      j = with(std::move(j), trajectory_json(*k.root_trajectory));
      j["relative_gap_q"] = (r.simple->decision - k.root.x) / k.root.x;
      j["apogee_gap_m"] = r.trajectory->apogee_m - k.root_trajectory->apogee_m;
    }
    return j;
  });
}

ordered_json implicit_scheme_json(const Row& r) {
  return constant_q_block(r, [](const ConstantQChecks& k) {
    ordered_json j = trajectory_json(k.implicit);
    j["apogee_error_estimate_m"] = k.implicit_error.error;
    j["apogee_extrapolated_m"] = k.implicit_error.extrapolated;
    return j;
  });
}

ordered_json approximate_json(const Row& r) {
  if (!r.simple || !r.trajectory || r.strategy != Strategy::kConstantMdot)
    return nullptr;
  const auto* a = approximate(r);
  if (!a)
    return {{"available", false}, {"message", kNotApplicable}};
  if (a->unavailable)
    return {{"available", false}, {"message", *a->unavailable}};
  ordered_json j = {{"available", true}, {"mass_flow_kg_s", a->mass_flow_kg_s}};
  j = with(std::move(j), trajectory_json(a->trajectory));
  j["stationarity_root"] = with(root_json(a->root), {{"burnout_velocity_m_s", a->root.x}});
  ordered_json flown = trajectory_json(a->flown);
  flown["apogee_loss_m"] = r.trajectory->apogee_m - a->flown.apogee_m;
  j["flown_with_implicit_scheme"] = std::move(flown);
  return j;
}

ordered_json limits_json(const Row& r) {
  if (!r.simple || !r.simple->limited)
    return nullptr;
  const LimitedOptimum& l = *r.simple->limited;
  ordered_json free;
  free[info(r.strategy).decision_key] = l.unconstrained_decision;
  free = with(std::move(free), trajectory_json(l.unconstrained.trajectory));
  free["loads"] = loads_json(l.unconstrained.loads);
  return {{"active", l.active.empty() ? ordered_json(nullptr) : ordered_json(l.active)},
          {"unconstrained", std::move(free)}};
}

ordered_json motor_json(const Row& r) {
  if (!r.motor || r.best)
    return nullptr;
  const Motor& m = r.motor->motor;
  const ThrustCurve& c = m.curve;
  return {{"total_impulse_Ns", c.total_impulse_Ns()},
          {"propellant_mass_kg", m.propellant_mass_kg},
          {"motor_mass_kg", m.total_mass_kg},
          {"exhaust_velocity_m_s", m.exhaust_velocity_m_s()},
          {"isp_s", m.exhaust_velocity_m_s() / units::kStandardGravity},
          {"curve_burn_time_s", c.burn_time_s()},
          {"peak_thrust_N", c.peak_thrust_N()},
          {"average_thrust_N", c.total_impulse_Ns() / c.burn_time_s()}};
}

ordered_json best_limit_json(const Row& r) {
  if (!r.motor || !r.best || r.motor->best_active_limit.empty())
    return nullptr;
  ordered_json j = {{"active_limit", r.motor->best_active_limit},
                    {"unconstrained_time_scale", r.motor->best_unconstrained_time_scale}};
  if (!r.motor->best_infeasible.empty())
    j["infeasible"] = r.motor->best_infeasible;
  return j;
}

}  // namespace apogee::optimize_parts

#pragma once
// Path limits that do not bind the optimal program (docs/reference/limits.md; internal to the
// case layer): where the unconstrained optimal program keeps a spec's acceleration and max-q
// limits with margin, it is the limited problem's optimum too (the unconstrained optimum is
// feasible), so the case's answer is it, to the bit; the limited solvers (other warm starts,
// path constraints, the limits' arcs) would only add their own errors.

#include <functional>
#include <optional>

#include "apogee/case/case_result.hpp"

namespace apogee {

//! The spec without its path limits (vehicle.max_acceleration_g, vehicle.max_dynamic_pressure_Pa).
CaseSpec without_path_limits(const CaseSpec& spec);

//! True when `loads` keep each path limit of `limits` (acceleration, dynamic pressure) below
//! the limit by kLimitSlack of it; an impulse keeps no acceleration limit, a peak that is not
//! known (NaN) none.
bool keeps_path_limits(const FlightLoads& loads, const FlightLimits& limits);

//! The optimal program of a case whose path limits do not bind: `solve` on the spec without
//! them, when the loads of its program (`loads`) keep them with margin (keeps_path_limits),
//! marked solved_without_path_limits. Empty when the spec has no path limits, when one binds,
//! or when the unconstrained problem fails (the limited one is then solved as it is).
std::optional<OptimalProgram> optimal_within_slack_limits(
    const CaseSpec& spec, const std::function<OptimalProgram(const CaseSpec&)>& solve,
    const std::function<FlightLoads(const OptimalProgram&, const CaseSpec&)>& loads);

}  // namespace apogee

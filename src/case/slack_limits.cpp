// Path limits that do not bind the optimal program (slack_limits.hpp): the case without them,
// and the check that the unconstrained optimum keeps them with margin.

#include "slack_limits.hpp"

#include <cmath>

#include "apogee/core/error.hpp"

namespace apogee {

CaseSpec without_path_limits(const CaseSpec& spec) {
  CaseSpec free = spec;
  free.max_acceleration_g.reset();
  free.max_dynamic_pressure_Pa.reset();
  return free;
}

bool keeps_path_limits(const FlightLoads& loads, const FlightLimits& limits) {
  auto keeps = [](const Peak& peak, const std::optional<double>& limit) {
    return !limit || peak.value <= *limit * (1.0 - kLimitSlack);  // false for a NaN peak
  };
  if (limits.acceleration_m_s2 && loads.impulse)
    return false;
  return keeps(loads.acceleration_m_s2, limits.acceleration_m_s2) &&
         keeps(loads.dynamic_pressure_Pa, limits.dynamic_pressure_Pa);
}

std::optional<OptimalProgram> optimal_within_slack_limits(
    const CaseSpec& spec, const std::function<OptimalProgram(const CaseSpec&)>& solve,
    const std::function<FlightLoads(const OptimalProgram&, const CaseSpec&)>& loads) {
  if (!has_path_limits(spec))
    return std::nullopt;
  const CaseSpec free = without_path_limits(spec);
  try {
    OptimalProgram o = solve(free);
    if (!keeps_path_limits(loads(o, free), flight_limits(spec)))
      return std::nullopt;
    o.solved_without_path_limits = true;
    return o;
  } catch (const PhysicsError&) {
    return std::nullopt;  // the limited problem is solved as it is, and fails as it does
  }
}

}  // namespace apogee

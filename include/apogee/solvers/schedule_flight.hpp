#pragma once
// The flight of a given mass-flow schedule (the optimal program of a nominal case flown open
// loop on another rocket, docs/reference/dispersion.md): an impulse at t = 0, then mdot(t)
// linear between the schedule's rows, thrust mdot c(h), integrated by Boost.Odeint's controlled
// Dormand-Prince 5(4) row interval by row interval (no step straddles a kink), then the coast of
// adaptive_flight.hpp. The burn ends where the propellant does: earlier than the schedule when
// the rocket has less, at the last row's flow after it when it has more.

#include <vector>

#include "apogee/models/flight_model.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/adaptive_flight.hpp"

namespace apogee {

struct MassFlowSchedule {
  double impulse_kg = 0;               //!< burnt at t = 0 (v_0 = c ln(m_o / (m_o - impulse)))
  std::vector<double> t_s;             //!< non-decreasing (equal times: a step in the flow)
  std::vector<double> mass_flow_kg_s;  //!< >= 0, linear between rows
};

//! @throw PhysicsError for a schedule that is no schedule (fewer than 2 rows, times decreasing,
//! a negative or non-finite flow, a last flow of 0 with propellant left), FallBackError when the
//! rocket falls back during the burn, PhysicsError as fly_adaptive.
Trajectory fly_schedule(const FlightModel& f, const MassFlowSchedule& schedule,
                        const AdaptiveSettings& s, std::vector<FlightSample>* samples = nullptr);

}  // namespace apogee

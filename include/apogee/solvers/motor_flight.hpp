#pragma once
// The flight of a rocket on a solid motor's thrust curve (motor.hpp), in any flight model:
// held on the pad while the thrust does not exceed the weight (the propellant burning all the
// same), then the one equation of motion with T = T_s(t) and mdot = T / c, integrated by
// Boost.Odeint's controlled Dormand-Prince 5(4) between the curve's rows (the thrust is linear
// on each, so no step straddles a kink), then the coast of adaptive_flight.hpp to the apogee.

#include <optional>
#include <vector>

#include "apogee/models/flight_model.hpp"
#include "apogee/models/motor.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/adaptive_flight.hpp"
#include "apogee/solvers/plane_flight.hpp"

namespace apogee {

//! One flight on a motor.
struct MotorFlight {
  Trajectory trajectory;             //!< burn_time_s: the end of the (scaled) curve
  double liftoff_time_s = 0;         //!< when the thrust first exceeds the weight
  std::optional<PlaneFlight> plane;  //!< a flight in the launch plane: its own answers
};

//! The lift-off time of `motor` stretched by `time_scale` on a rocket of launch mass m_o in
//! gravity g at the pad: the first t with T_s(t) > m(t) g + R, m(t) = m_o - (propellant burnt),
//! R a constant force held against it at rest (the wind's drag on a rail; g then the weight's
//! component along the rail). @throw LiftoffError when the thrust never exceeds the weight.
double motor_liftoff_time(const Motor& motor, double time_scale, double m_o_kg, double g_m_s2,
                          double resistance_N = 0.0);

//! The largest time scale at which the motor still lifts the rocket off:
//! max over the curve of T(tau) / (m(tau) g) (the lift-off condition at scale s is
//! T(tau) / s > m(tau) g for some tau).
double motor_max_time_scale(const Motor& motor, double m_o_kg, double g_m_s2);

//! Flies the motor stretched by `time_scale` (> 0) in the flight model f, whose m_o and m_r
//! must hold the motor (m_o - m_r = its propellant) and whose exhaust velocity must be the
//! motor's c. @throw LiftoffError as motor_liftoff_time; FallBackError when the rocket falls
//! back after lift-off; PhysicsError as fly_adaptive.
MotorFlight fly_motor(const FlightModel& f, const Motor& motor, double time_scale,
                      const AdaptiveSettings& s, std::vector<FlightSample>* samples = nullptr);

}  // namespace apogee

#pragma once
// A flight in the launch plane (docs/theory/plane.md): held on the rail until the force along it
// is positive, along the rail to its end, then free flight (the rigid body or the point mass of
// plane_model.hpp) through the burn and the coast to the apogee, and the ballistic fall to the
// ground. Boost.Odeint's controlled Dormand-Prince 5(4) with steps that end on every row of a
// thrust curve; the events (rail exit, burnout, apogee, impact) located by TOMS 748 on the
// Dormand-Prince step from the last accepted state, so to the integrator's own accuracy.

#include <cstdint>
#include <vector>

#include "apogee/models/motor.hpp"
#include "apogee/models/plane_model.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/adaptive_flight.hpp"

namespace apogee {

//! The burn of a strategy as a law of time and state (docs/theory/plane.md, section 5).
struct PlaneBurn {
  enum class Law : std::uint8_t {
    kMotor,         //!< T_s(t) of `motor` at time scale `parameter`, mdot = T / c
    kConstantFlow,  //!< mdot = `parameter` (kg/s), T = mdot c(z)
    kConstantQ,     //!< T = m g(z) + K(z, |w|) q^2, q = `parameter` (m/s), mdot = T / c(z)
  };
  Law law = Law::kMotor;
  double parameter = 1.0;
  const Motor* motor = nullptr;  //!< kMotor only; must outlive the flight
};

//! One accepted step, for `apogee simulate` and the loads.
struct PlaneSample {
  const char* phase;  //!< "pad", "rail", "burn", "coast" or "descent"
  double t_s;
  PlaneState x;
  Propulsion propulsion;
  PlaneAir air;
};

//! What a flight in the plane answers besides the vertical Trajectory's fields.
struct PlaneFlight {
  //! burn and coast as the vertical flight's: the burnout speed |V| and height z, the apogee
  //! (the largest z) and the coast's time and height gain.
  Trajectory trajectory;
  double liftoff_time_s = 0;          //!< when the force along the rail first turns positive
  double rail_exit_time_s = 0;        //!< the end of the rail (the lift-off without a rail)
  double rail_exit_velocity_m_s = 0;  //!< |V| there
  double downrange_at_apogee_m = 0;   //!< x at the apogee
  //! largest |alpha| over the accepted steps, rail exit to apogee, and when
  double max_angle_of_attack_deg = 0, max_angle_of_attack_time_s = 0;
  double flight_path_angle_at_burnout_deg = 0;  //!< atan2(V_z, V_x) at burnout
  double impact_range_m = 0;                    //!< x where the ballistic fall meets z = 0
  double impact_time_s = 0;
};

//! Flies `burn` in the plane model p; a burn that ends on the rail coasts along it to its end.
//! @throw LiftoffError when the force along the rail never turns positive; FallBackError when
//! the apogee comes before burnout or the rocket stops on the rail; PhysicsError when the state
//! leaves the models' range or s.max_steps is exceeded.
PlaneFlight fly_plane(const PlaneModel& p, const PlaneBurn& burn, const AdaptiveSettings& s,
                      std::vector<PlaneSample>* samples = nullptr);

}  // namespace apogee

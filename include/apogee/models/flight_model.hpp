#pragma once
// A vertical flight model beyond the paper's: atmosphere, gravity, thrust and drag coefficient
// behind their interfaces, with the vehicle. The equation of motion is Eq. 1a with every
// constant made a function of the state:
//   m dv/dt = mdot c(p_a(h)) - K(h, v) v |v| - m g(h),  K = Cd(v / a(h)) rho(h) S / 2.

#include <memory>
#include <string>
#include <vector>

#include "apogee/models/atmosphere.hpp"
#include "apogee/models/drag.hpp"
#include "apogee/models/equation_of_motion.hpp"
#include "apogee/models/gravity.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/models/thrust.hpp"

namespace apogee {

struct FlightModel {
  std::shared_ptr<const Atmosphere> atmosphere;
  std::shared_ptr<const Gravity> gravity;
  std::shared_ptr<const Thrust> thrust;
  std::shared_ptr<const DragCoefficient> drag;
  double m_o = 0;      //!< launch mass (kg)
  double m_r = 0;      //!< burnout (dry) mass (kg)
  double area_m2 = 0;  //!< cross-section S (m^2)

  //! K = Cd(M) rho S / 2 (Eq. 1b with the local air and Mach number, kg/m).
  double drag_constant(const AirState& air, double v_m_s) const;
  //! Effective exhaust velocity at altitude h (m/s).
  double exhaust_velocity(double h_m) const;
  //! exhaust_velocity(0): where a nozzle's thrust is lowest (the air thins above).
  //! @throw PhysicsError, saying why, unless it is > 0 and finite (a nozzle over-expanded past
  //! the launch pressure, or air without a pressure).
  double launch_exhaust_velocity() const;
  //! The paper's model frozen at the launch conditions (K at Mach 0, g and c at h = 0): the
  //! starting point of the searches and the paper model when every part is constant.
  PaperModel at_launch() const;
  //! One line per part, for the output.
  std::vector<std::string> description() const;
};

//! The local conditions of the one equation of motion (equation_of_motion.hpp) at the state x:
//! air at the altitude clamped into the atmosphere's range (so that the trial stages of a long
//! step may leave it; callers check accepted states), gravity at the altitude itself,
//! D = K(h, v) v |v| with K at the local Mach number, c at the local pressure.
LocalConditions local_conditions(const FlightModel& f, const AscentState& x);

}  // namespace apogee

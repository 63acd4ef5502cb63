#pragma once
// The rocket in its pitch plane (docs/theory/plane.md): the launch rail, the wind, the stability
// of a finned rocket (normal force at the centre of pressure, pitch damping, pitch inertia), and
// the equations of motion of the rigid body, of the point mass that flies a gravity turn, and of
// the rocket on its rail. State (x, z, V_x, V_z, theta, omega, m): x downrange, z above the
// launch site, theta the body axis from the horizontal, omega its rate.

#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "apogee/models/equation_of_motion.hpp"
#include "apogee/models/flight_model.hpp"
#include "apogee/models/wind.hpp"

namespace apogee {

using PlaneState = Eigen::Matrix<double, 7, 1>;
inline constexpr Eigen::Index kDownrange = 0;  //!< x (m)
inline constexpr Eigen::Index kHeight = 1;     //!< z above the launch site (m)
inline constexpr Eigen::Index kVx = 2;         //!< V_x (m/s)
inline constexpr Eigen::Index kVz = 3;         //!< V_z (m/s)
inline constexpr Eigen::Index kPitch = 4;      //!< theta (rad)
inline constexpr Eigen::Index kPitchRate = 5;  //!< omega (rad/s)
inline constexpr Eigen::Index kPlaneMass = 6;  //!< m (kg)

//! The launch rail: its elevation from the horizontal and its length.
struct LaunchRail {
  double elevation_deg = 90;  //!< E in (0, 90]
  double length_m = 0;        //!< L >= 0; 0: the rocket leaves the pad free
  double elevation_rad() const { return elevation_deg * M_PI / 180.0; }
  //! (cos E, sin E), exactly (0, 1) straight up (where cos(pi / 2) would lean it by 6e-17, and
  //! a gravity turn leaves the vertical from any lean).
  Eigen::Vector2d direction() const;
};

//! What makes a finned rocket turn into the wind (docs/theory/plane.md, section 3).
struct PitchStability {
  double normal_force_slope_per_rad = 0;  //!< CN_alpha > 0
  double static_margin_cal = 0;  //!< the centre of pressure behind the centre of mass, in diameters
  double pitch_damping_m2 = 0;   //!< K_d = sum of CN_alpha,i l_i^2 >= 0
  double pitch_inertia_kg_m2 = 0;  //!< I_dry: the rocket with its empty motor, > 0
  //! k^2 of the propellant about the centre of mass: a solid cylinder of the motor's diameter d
  //! and length L, d^2 / 16 + L^2 / 12 (m^2).
  double propellant_gyration_m2 = 0;
};

//! k^2 = d^2 / 16 + L^2 / 12 of a solid cylinder about a diameter through its middle (m^2).
double cylinder_gyration_m2(double diameter_m, double length_m);

//! A flight in the launch plane.
struct PlaneModel {
  FlightModel flight;  //!< air, gravity, exhaust, Cd(Mach), masses and S
  double diameter_m = 0;
  LaunchRail rail;
  Wind wind;
  //! Absent: the point mass whose thrust and drag lie along its velocity (calm air only).
  std::optional<PitchStability> stability;
  //! The rigid body or the point mass, in words.
  std::string description() const;
};

//! The air around the rocket at one state.
struct PlaneAir {
  double wx_m_s = 0, wz_m_s = 0;  //!< air-relative velocity w = V - (W(z), 0)
  double speed_m_s = 0;           //!< |w|
  double alpha_rad = 0;           //!< atan2(w . n, w . e); 0 for the point mass
  double density_kg_m3 = 0;
  double dynamic_pressure_Pa = 0;   //!< rho |w|^2 / 2
  double mach = 0;                  //!< |w| / a (NaN without a speed of sound)
  double drag_N = 0;                //!< q_bar S Cd(M), axial
  double exhaust_velocity_m_s = 0;  //!< c(p_a(z))
  double gravity_m_s2 = 0;          //!< g(z)
  double drag_constant_kg_m = 0;    //!< K = Cd rho S / 2, for the constant-q law
};

//! The body axis of the state: (cos theta, sin theta) for the rigid body; for the point mass the
//! direction of V (the rail's while V = 0).
Eigen::Vector2d plane_axis(const PlaneModel& p, const PlaneState& x);

//! The air at the state x (altitude clamped into the atmosphere's range, as local_conditions).
PlaneAir plane_air(const PlaneModel& p, const PlaneState& x);

//! dx/dt in free flight: the rigid body (section 3) or the point mass (section 4).
PlaneState plane_rate(const PlaneModel& p, const PlaneState& x, const PlaneAir& a,
                      const Propulsion& thrust);

//! dx/dt of the ballistic fall after the apogee (section 5): the drag against the air-relative
//! velocity w, the attitude not followed (theta and omega held).
PlaneState fall_rate(const PlaneModel& p, const PlaneState& x, const PlaneAir& a);

//! The force along the rail at rest or in motion: T - q_bar S Cd - m g(z) sin E (N).
double rail_force_N(const PlaneModel& p, const PlaneState& x, const PlaneAir& a, double thrust_N);

//! dx/dt on the rail (section 5): along the rail only, theta = E, never backwards.
PlaneState rail_rate(const PlaneModel& p, const PlaneState& x, const PlaneAir& a,
                     const Propulsion& thrust);

}  // namespace apogee

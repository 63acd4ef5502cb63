#pragma once
// Test support: an independent reference integration of the flight from an inclined rail in wind
// with the rocket a rigid body in its pitch plane (docs/theory/plane.md, the contract), and the
// cases issue 34 names. Written from the page's equations, not from the library's solvers: its
// own thrust rows, lift-off, rail phase, equations of motion (plane.md section 3, the point mass
// of section 4), a fixed-step classical RK4 that lands on every thrust-curve row and on burnout,
// and events (rail exit, wind-table rows, apogee, impact, extrema of the angle of attack) located
// by re-integrating the step's partial length, bisected to the last bit. Only the air and gravity
// models (apogee::Atmosphere, apogee::Gravity) and the motor file reader are the library's (they
// have tests of their own).
//
// Accuracy (tests/test_plane_reference.cpp): the global error is of order 4 in the step (the
// differences of successive halvings from 8 ms shrink 13.6x to 15.9x where they stand above the
// rounding, measured), and at kDefaultStep_s the Richardson estimate 16/15 (Q(h) - Q(h/2)) of
// the error in apogee, downrange at apogee, rail exit speed and impact range is at most 1.2e-11
// relative over the M1670 cases (the test requires 1e-8, a margin of 100 for a 1e-6
// comparison); the rounding of the state's sums is ~2e-13. A flight to the impact takes 40-60 ms
// (rigid body) or 13 ms (point mass).

#include <array>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "apogee/models/atmosphere.hpp"
#include "apogee/models/gravity.hpp"

namespace apogee::testing_support {

//! The rocket without its motor, and its stability keys (plane.md section 3).
struct PlaneRocket {
  double dry_mass_kg = 0;       //!< without the motor (or the constant-flow engine's empty mass)
  double diameter_m = 0;        //!< d, the reference area S = pi d^2 / 4 and the caliber
  double drag_coefficient = 0;  //!< Cd, constant
  bool point_mass = false;      //!< no stability keys: the gravity turn of plane.md section 4
  double normal_force_slope_per_rad = 0;  //!< CN_alpha, constant
  double static_margin_cal = 0;           //!< x_cp = -static_margin_cal d
  double pitch_damping_m2 = 0;            //!< K_d = sum of CN_alpha,i l_i^2
  double pitch_inertia_kg_m2 = 0;         //!< I_dry, the rocket with its empty motor
};

//! A solid motor: T linear between rows, 0 after the last, mdot = T / c, c = I / m_p.
struct PlaneMotorCurve {
  std::vector<double> time_s, thrust_N;  //!< the rows; (0, 0) is put in front of a later start
  double propellant_mass_kg = 0;
  double total_mass_kg = 0;  //!< loaded
  double diameter_m = 0;     //!< d_m and L_m: k^2 = d_m^2 / 16 + L_m^2 / 12
  double length_m = 0;
  double time_scale = 1;  //!< s: T_s(t) = T(t / s) / s
};

//! A constant-flow burn: mdot constant for m_p / mdot seconds, T = mdot c, c constant.
struct PlaneConstantFlow {
  double mass_flow_kg_s = 0;
  double exhaust_velocity_m_s = 0;
  double propellant_mass_kg = 0;
  double empty_mass_kg = 0;  //!< the engine without propellant, added to the rocket's dry mass
  double diameter_m = 0;     //!< the propellant's cylinder, for k^2 as PlaneMotorCurve's
  double length_m = 0;
};

struct PlaneLaunch {
  double elevation_deg = 90;  //!< E, from the horizontal
  double rail_length_m = 0;   //!< L; 0: the rail exit is the lift-off
};

//! W(z) (m/s, + blowing downrange): the constant, or when altitude_m is not empty the table,
//! linear between rows (altitudes above the site, ascending) and held beyond them.
struct PlaneWind {
  double speed_m_s = 0;
  std::vector<double> altitude_m, table_speed_m_s;
  double at(double z_m) const;
  //! dW/dz (1/s), 0 beyond the table.
  double slope(double z_m) const;
};

struct PlaneReferenceInput {
  PlaneRocket rocket;
  std::variant<PlaneMotorCurve, PlaneConstantFlow> burn;
  PlaneLaunch launch;
  PlaneWind wind;
  std::shared_ptr<const Atmosphere> atmosphere;  //!< rho(z) (the Mach number is not needed)
  std::shared_ptr<const Gravity> gravity;        //!< g(z), z above the site
};

//! The step of the accuracy stated at the top (s).
inline constexpr double kDefaultStep_s = 2e-3;

struct PlaneReferenceSettings {
  double step_s = kDefaultStep_s;  //!< nominal RK4 step; shortened to land on rows and burnout
  bool to_impact = true;           //!< fly the ballistic fall after the apogee
};

//! What a flight gives; times from ignition.
struct PlaneReferenceResult {
  double liftoff_time_s = 0;
  double rail_exit_time_s = 0, rail_exit_velocity_m_s = 0;
  double burnout_time_s = 0;
  double flight_path_angle_at_burnout_deg = 0;  //!< atan2(V_z, V_x) of the ground velocity
  double apogee_m = 0, downrange_at_apogee_m = 0, apogee_time_s = 0;
  double max_angle_of_attack_deg = 0;            //!< max |alpha| from the rail exit to the apogee
  double impact_range_m = 0, impact_time_s = 0;  //!< only with to_impact
  double max_descent_angle_of_attack_deg = 0;    //!< 0: the ballistic fall has no attitude
  //! Steps across which alpha passed +-180 degrees (the flow from behind): the normal force
  //! -q S CN_alpha alpha of plane.md section 3 jumps there, and the step loses its order.
  int tail_first_crossings = 0;
  long steps = 0;  //!< RK4 steps taken (the events' trial steps not counted)
};

//! Flies `in`: lift-off at rest on the rail, the rail, free flight from theta = E, omega = 0 to
//! the apogee and (to_impact) on to z = 0. @throw std::invalid_argument on a point mass in wind
//! (plane.md section 1), on a point mass with no rail below 90 degrees (off the rail at rest its
//! e = V / |V| turns across the rail at once: T = m g sin E there, so dV/dt = g cos E
//! (sin E, -cos E)), or a malformed input; std::runtime_error when the rocket never lifts off or
//! slides back on the rail.
PlaneReferenceResult fly_plane_reference(const PlaneReferenceInput& in,
                                         const PlaneReferenceSettings& s = {});

// ---- The cases of issue 34 --------------------------------------------------------------------

//! The Cesaroni M1670 of configs/motors/Cesaroni_M1670.eng (its RASP header gives d_m = 75 mm
//! and L_m = 757 mm), read with the library's motor file reader.
PlaneMotorCurve m1670_motor();

//! Stability keys of a plausible 98 mm finned rocket, 3.0 m long, 10.13 kg with its empty M1670:
//! CN_alpha 10 /rad, nose 2 /rad and fins 8 /rad; static margin 1.85 cal, x_cp = -0.1813 m; the
//! nose's centre of pressure 1.2 m ahead of the centre of mass, so the fins' at
//! l_f = (2 * 1.2 + 10 * 0.1813) / 8 = 0.526625 m behind it; K_d = 2 * 1.2^2 + 8 * l_f^2 =
//! 5.0987 m^2; I_dry = 10.13 * 3.0^2 / 12 = 7.5975 kg m^2 (a slender uniform rod).
inline constexpr double kCaseNormalForceSlope_per_rad = 10.0;
inline constexpr double kCaseStaticMargin_cal = 1.85;
inline constexpr double kCaseFinArm_m = (2.0 * 1.2 + 10.0 * 1.85 * 0.098) / 8.0;
inline constexpr double kCasePitchDamping_m2 =
    2.0 * 1.2 * 1.2 + 8.0 * kCaseFinArm_m * kCaseFinArm_m;
inline constexpr double kCasePitchInertia_kg_m2 = 10.13 * 3.0 * 3.0 / 12.0;

//! The wind table of the case "wind_table" (altitude above the site m, speed m/s).
inline constexpr std::array<double, 4> kCaseWindAltitude_m = {0.0, 200.0, 1000.0, 3000.0};
inline constexpr std::array<double, 4> kCaseWindSpeed_m_s = {3.0, 5.0, 8.0, 12.0};

//! One case: the M1670 rocket (8 kg without the motor, 98 mm, Cd 0.5) from a 1400 m site, U.S.
//! 1976 air, inverse-square gravity g_s 9.80665 m/s^2, R 6371000 m; or, constant_flow, the same
//! rocket with a constant-flow engine of the M1670's masses: 3.101 kg of propellant at
//! 1.0 kg/s, c = 2000 m/s, 2.130 kg empty (a spec's vehicle.dry_mass_kg 10.13).
struct PlaneReferenceCase {
  const char* name;
  double elevation_deg;
  double rail_length_m;
  double wind_m_s;  //!< the constant wind (ignored with wind_table)
  bool wind_table;  //!< kCaseWindAltitude_m / kCaseWindSpeed_m_s
  bool point_mass;  //!< no stability keys (calm air only)
  bool constant_flow;
};

inline constexpr std::array<PlaneReferenceCase, 10> kPlaneReferenceCases = {{
    {"m1670_e85_r3_calm", 85, 3, 0, false, false, false},
    {"m1670_e85_r2_wind+5", 85, 2, 5, false, false, false},
    {"m1670_e85_r5_wind-5", 85, 5, -5, false, false, false},
    {"m1670_e85_r4_wind+8", 85, 4, 8, false, false, false},
    {"m1670_e80_r3_calm", 80, 3, 0, false, false, false},
    {"m1670_e80_r2_wind-8", 80, 2, -8, false, false, false},
    {"m1670_e80_r5_wind+6", 80, 5, 6, false, false, false},
    {"m1670_e85_r3_wind_table", 85, 3, 0, true, false, false},
    {"m1670_e85_r3_calm_point_mass", 85, 3, 0, false, true, false},
    {"flow_e85_r3_calm_point_mass", 85, 3, 0, false, true, true},
}};

//! The input of case `c`, its atmosphere and gravity built here (the library's models).
PlaneReferenceInput plane_reference_input(const PlaneReferenceCase& c);

}  // namespace apogee::testing_support

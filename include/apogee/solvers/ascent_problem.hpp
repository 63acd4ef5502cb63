#pragma once
// The Goddard problem that the direct, indirect and shooting solvers share
// (docs/theory/goddard.md): the physics of a vertical ascent (AscentDynamics: any drag D(h, v),
// gravity g(h) and exhaust velocity c(h), with their partials), and one problem on it
// (DirectProblem): maximise the apogee burning exactly m_o - m_r, under an optional mass-flow bound
// and path limits.
//
//   dh/dt = v,   m dv/dt = mdot c(h) - D(h, v) - m g(h),   dm/dt = -mdot,   m: m_o -> m_r.

#include <functional>
#include <optional>
#include <vector>

#include "apogee/models/equation_of_motion.hpp"
#include "apogee/models/paper_model.hpp"

namespace apogee {

//! The model's functions and their partial derivatives at (h, v), SI units (or any consistent
//! units). Subscripts are partial derivatives: D_v = dD/dv, c_hh = d2c/dh2.
struct DynamicsPartials {
  double D = 0, D_h = 0, D_v = 0, D_hv = 0, D_vv = 0;
  double g = 0, g_h = 0;
  double c = 0, c_h = 0, c_hh = 0;
};

//! The physics of a vertical ascent, pluggable: any altitude-dependent atmosphere, gravity or
//! nozzle fits (SI units, or any consistent normalised units).
struct AscentDynamics {
  //! Drag force D(h, v) along -v (N): signed, D > 0 for v > 0 (e.g. K v |v|).
  std::function<double(double h, double v)> drag;
  //! Gravitational acceleration g(h) (m/s^2), > 0.
  std::function<double(double h)> gravity;
  //! Effective exhaust velocity c(h) (m/s), > 0: thrust = mdot c(h).
  std::function<double(double h)> exhaust_velocity;
  //! Optional: the air's density rho(h) (kg/m^3), for a dynamic-pressure limit.
  std::function<double(double h)> density;
  //! Optional: the partials at (h, v) given altitude and speed steps (dh, dv) for the
  //! differences a model cannot avoid; empty: central differences of the three functions
  //! (partials_by_differences, indirect_optimal.hpp). A model gives it to be faster (sharing
  //! one evaluation of the air between D, D_h and c), not different.
  std::function<DynamicsPartials(double h, double v, double dh, double dv)> partials;
  //! Optional: the Mach numbers where D's slope in v jumps (a Cd(Mach) table's kinks, ascending)
  //! and the speed of sound a(h) (m/s); the indirect method takes its partials from one side of
  //! a kink and holds the Mach number on it (docs/theory/goddard.md, "Cd(Mach) tables").
  std::vector<double> kink_mach;
  std::function<double(double h)> speed_of_sound;
};

//! The local conditions of the one equation of motion (equation_of_motion.hpp) at the state x:
//! c(h), D(h, v), g(h); the drag constant is NaN (D need not be K v |v|).
LocalConditions local_conditions(const AscentDynamics& d, const AscentState& x);

//! The paper's model (Eq. 1a): D = K v |v|, constant g and c = v_j.
AscentDynamics paper_dynamics(const PaperModel& model);

//! One Goddard problem: maximise the apogee h(t_f) (v(t_f) = 0) burning exactly m_o - m_r.
struct DirectProblem {
  AscentDynamics dynamics;
  double m_o = 0;                       //!< launch mass (kg)
  double m_r = 0;                       //!< burnout (dry) mass (kg)
  double h_o = 0;                       //!< launch altitude (m)
  std::optional<double> max_mass_flow;  //!< bound on mdot (kg/s); empty: unbounded (impulses)
  //! Path constraints on the burn (docs/reference/limits.md): 1/2 rho v^2 (needs
  //! dynamics.density) and the sensed acceleration (mdot c - D) / m, at every RK4 node.
  std::optional<double> max_dynamic_pressure_Pa, max_acceleration_m_s2;
};

//! @throw PhysicsError unless m_o > m_r > 0 and h_o is finite; LiftoffError if the mass-flow
//! bound does not lift the rocket off; std::invalid_argument if a dynamics function is unset.
void check_problem(const DirectProblem& p);

//! The paper's model as a direct problem; a thrust bound T_max (N) becomes mdot <= T_max / v_j.
DirectProblem paper_direct_problem(const PaperModel& model, std::optional<double> max_thrust = {});

//! The COPS 3.0 Goddard rocket (problem 10; Bryson 1999), normalised units: h_o = 1, m_o = 1,
//! m_r = 0.6, c = 0.5, D = 310 v |v| exp(-500 (h - 1)), g = 1/h^2, T <= 3.5 (mdot <= 7).
DirectProblem cops_goddard_problem();

}  // namespace apogee

#pragma once
// The one equation of motion of apogee: vertical flight of a rocket of varying mass,
//   dh/dt = v,   m dv/dt = T - D(h, v) - m g(h),   dm/dt = -mdot,
// for the state x = (h, v, m) as an Eigen::Vector3d. It is Eq. 1a of the paper with every
// constant made a function of the state (T = mdot v_j, D = K v^2, constant g in the paper).
//
// Three pieces, so that every integrator shares the same right-hand side:
//  * the flight model gives the local conditions at a state (exhaust velocity, drag constant and
//    drag force, gravity): local_conditions(model, x), one per model (PaperModel here,
//    FlightModel in flight_model.hpp, AscentDynamics in direct_optimal.hpp);
//  * the burn law gives thrust and mass flow from the state and those conditions (constant mass
//    flow, constant q throttle, constant thrust, coast);
//  * ascent_rate() combines them: the equation above, written once.
// ascent_ode(model, law) is the system for Boost.Odeint; AscentRk4 and AscentDopri5
// (ascent_steppers.hpp) are its steppers (vector_space_algebra on Eigen). Users: the adaptive
// flight (fly_adaptive), the direct method (fly_program), the Goddard full-thrust boost. The
// paper's closed forms (constant q, Eqs. 5-9; coast, Eqs. 14-16; the singular arc) and the implicit
// scheme (Eq. 17) are exact or faster specialisations of the same equation;
// tests/models/test_equation_of_motion.cpp checks each of them against ascent_ode integrated by
// odeint.

#include <cmath>

#include <Eigen/Core>

#include "apogee/models/paper_model.hpp"

namespace apogee {

//! State of a vertical ascent: (h (m), v (m/s), m (kg)).
using AscentState = Eigen::Vector3d;
inline constexpr Eigen::Index kAltitude = 0;  //!< index of h in AscentState
inline constexpr Eigen::Index kVelocity = 1;  //!< index of v
inline constexpr Eigen::Index kMass = 2;      //!< index of m

//! What the surroundings do to the rocket at one state.
struct LocalConditions {
  double exhaust_velocity_m_s = 0;  //!< c: thrust = mdot c
  double drag_constant_kg_m = 0;    //!< K(h, v) with D = K v |v| (NaN when the model has none)
  double drag_N = 0;                //!< D along -v, signed (> 0 for v > 0)
  double gravity_m_s2 = 0;          //!< g(h) > 0
};

//! Thrust and the mass flow that produces it.
struct Propulsion {
  double thrust_N = 0;
  double mass_flow_kg_s = 0;
};

//! THE equation of motion: d/dt (h, v, m) = (v, (T - D - m g) / m, -mdot).
inline AscentState ascent_rate(const AscentState& x, const LocalConditions& c,
                               const Propulsion& p) {
  const double m = x[kMass];
  return {x[kVelocity], (p.thrust_N - c.drag_N - m * c.gravity_m_s2) / m, -p.mass_flow_kg_s};
}

//! The paper's model (Eq. 1a): c = v_j, D = K v |v|, constant g.
inline LocalConditions local_conditions(const PaperModel& model, const AscentState& x) {
  const double v = x[kVelocity];
  return {model.v_j, model.K, model.K * v * std::abs(v), model.g};
}

// Burn laws: thrust and mass flow at a state.

//! No thrust (the coast).
inline Propulsion coasting() {
  return {};
}
//! A constant mass flow (kg/s): T = mdot c.
inline Propulsion constant_mass_flow(double mdot, const LocalConditions& c) {
  return {mdot * c.exhaust_velocity_m_s, mdot};
}
//! A constant thrust (N): mdot = T / c.
inline Propulsion constant_thrust(double thrust_N, const LocalConditions& c) {
  return {thrust_N, thrust_N / c.exhaust_velocity_m_s};
}
//! The constant-q throttle law T = m g + K q^2 (q in m/s), mdot = T / c.
inline Propulsion constant_q_throttle(double q, const AscentState& x, const LocalConditions& c) {
  const double thrust = x[kMass] * c.gravity_m_s2 + c.drag_constant_kg_m * q * q;
  return {thrust, thrust / c.exhaust_velocity_m_s};
}

//! dx/dt of `model` under `law` (a callable (const AscentState&, const LocalConditions&) ->
//! Propulsion), as a Boost.Odeint system. Holds a reference to the model.
template <class Model, class Law>
struct AscentOde {
  const Model& model;
  Law law;
  AscentState rate(const AscentState& x) const {
    const LocalConditions c = local_conditions(model, x);
    return ascent_rate(x, c, law(x, c));
  }
  void operator()(const AscentState& x, AscentState& dxdt, double /*t*/) const { dxdt = rate(x); }
};

template <class Model, class Law>
AscentOde<Model, Law> ascent_ode(const Model& model, Law law) {
  return {model, law};
}

}  // namespace apogee

#pragma once
// Trajectories of a FlightModel by an adaptive integrator with error control and dense output:
// Boost.Odeint's controlled Dormand-Prince 5(4) stepper (runge_kutta_dopri5), state (h, v, m).
// The right-hand side is the one equation of motion (equation_of_motion.hpp) with the
// FlightModel's local conditions. Burnout (m = m_r) and apogee (v = 0) are located on the
// dense-output interpolant by solve_bracketed (roots.hpp, 1.8e-15 relative in t), so the event
// error is that of the interpolant, of the order of the step tolerance.

#include <vector>

#include "apogee/core/error.hpp"
#include "apogee/models/flight_model.hpp"
#include "apogee/models/liftoff.hpp"
#include "apogee/paper/optimum.hpp"

namespace apogee {

//! Tolerances of the error control (solver.rtol, solver.atol_m of the spec).
struct AdaptiveSettings {
  double rtol = 1e-10;  //!< relative tolerance per step
  double atol = 1e-8;   //!< absolute tolerance per step, on h (m), v (m/s) and m (kg) alike
  int max_steps = 1000000;
};

//! The mass-flow program of a burn.
enum class BurnProgram {
  kConstantFlow,  //!< mdot constant (parameter: kg/s)
  kConstantQ,     //!< throttle law T = m g(h) + K(h, v) q^2, mdot = T / c(h) (parameter: q, m/s)
};

//! One accepted step of a flight, for `apogee simulate`.
struct FlightSample {
  const char* phase;  //!< "pad" (held down: thrust not above the weight), "burn" or "coast"
  double t_s, h_m, v_m_s, m_kg, mass_flow_kg_s, thrust_N;
};

//! Mass flow of `program` in the state (h, v, m) (kg/s).
double program_mass_flow(const FlightModel& model, BurnProgram program, double parameter,
                         double h_m, double v_m_s, double m_kg);

//! Integrates the burn of `program` from rest at h = 0 until m = m_r, then the coast until
//! v = 0. The models are evaluated at altitudes clamped into the atmosphere's range, so that the
//! trial stages of a long step (a coast through near-vacuum) may leave it; an accepted state
//! outside it is an error. @throw LiftoffError (check_liftoff) if the thrust does not exceed
//! the weight at lift-off; PhysicsError if the rocket falls back during the burn, the state
//! leaves the models' range, or max_steps is exceeded.
Trajectory fly_adaptive(const FlightModel& f, BurnProgram program, double parameter,
                        const AdaptiveSettings& s, std::vector<FlightSample>* samples = nullptr);

//! Throws PhysicsError naming `phase` when the accepted state x at time t is not finite, leaves
//! the atmosphere model's range, or `steps` exceeds s.max_steps.
void check_flight_state(const FlightModel& f, const AdaptiveSettings& s, const AscentState& x,
                        double t, int steps, const char* phase);

//! The coast at the burnout mass from `burnout` at time t_r until v = 0: the flight's
//! trajectory (its burn fields from the burnout state), the accepted steps appended to
//! `samples` (phase "coast") when given.
Trajectory coast_adaptive(const FlightModel& f, const AdaptiveSettings& s,
                          const AscentState& burnout, double t_r,
                          std::vector<FlightSample>* samples = nullptr);

}  // namespace apogee

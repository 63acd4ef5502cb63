#pragma once
// The optimal program of the Goddard problem from Pontryagin's necessary conditions, for any
// smooth vertical-ascent dynamics D(h, v), g(h), c(h) (docs/theory/goddard.md, "General models: the
// singular surface"): the boost (an impulse, or full mass flow when it is bounded) onto the
// singular surface S(h, v, m) = 0, the singular arc along it with the feedback mass flow that
// keeps dS/dt = 0, then the coast. Where the arc's flow would exceed a bound before burnout,
// the arc ends earlier, where the switching function returns to 0 at burnout, and full flow
// follows to burnout. Under a max-q limit (problem.max_dynamic_pressure_Pa) the boost ends on
// the limit where it would pass it, and the boundary arc q = q_max (docs/theory/limits.md §3, Eq.
// L1) runs until it meets the surface, burnout, or (bounded) where it needs more than the bound.
// Across the kinks of a Cd(Mach) table (unbounded, no max-q limit; docs/theory/goddard.md,
// "Cd(Mach) tables") the arc holds the Mach number on a kink where the slope of Cd rises
// (kMachHold) and jumps across one where it falls (an impulse, Eq. G7); each end of the launch
// impulse starts an extremal and the highest apogee is kept. Every phase is integrated by
// Boost.Odeint's controlled Dormand-Prince 5(4) with dense output; the switches (S = 0, m = m_r, v
// = 0) are located on the interpolant by TOMS 748.
//
// The result carries the checks of the conditions: the switching function's sign on each
// phase and H = 0 (from the costate equations integrated along the flight), the surface
// residual on the arc and the generalized Legendre-Clebsch condition.

#include <optional>
#include <string>
#include <vector>

#include "apogee/solvers/direct_optimal.hpp"

namespace apogee {

//! Central differences of the dynamics at (h, v) with steps dh and dv (exact for a drag
//! quadratic in v).
DynamicsPartials partials_by_differences(const AscentDynamics& d, double h, double v, double dh,
                                         double dv);

//! The singular surface and its gradient at (h, v, m) (docs/theory/goddard.md, Eq. G1):
//!   S = m (g - v^2 c_h / c) + D - v D_v - v D / c;
//! S > 0 below the surface (full thrust), S < 0 above it (coast). S is linear in m.
struct SurfacePoint {
  double S = 0, S_h = 0, S_v = 0, S_m = 0;
};
SurfacePoint singular_surface(const DynamicsPartials& p, double v, double m);

//! The mass flow that holds dS/dt = -S / tau on the surface (tau = 0: dS/dt = 0, Eq. G2).
double singular_mass_flow(const DynamicsPartials& p, const SurfacePoint& s, double v, double m,
                          double tau);

//! Numerical settings.
struct IndirectSettings {
  double rtol = 1e-10;  //!< Dormand-Prince relative tolerance
  double atol = 1e-8;   //!< Dormand-Prince absolute tolerance (h, v, m alike)
  int max_steps = 200000;
  //! Finite-difference steps of the partials, times the length c^2/g and speed c at launch.
  double fd_length = 1e-5, fd_speed = 1e-3;
  //! Relaxation time onto the surface (Baumgarte), times c/g at launch: corrects the drift of
  //! the integrated arc off S = 0 without changing the arc itself.
  double relaxation = 1e-3;
  //! Relative tolerance of the conditions (|switching function| on the arc, |H|, the
  //! transversality residual) before a case is reported as failing them.
  double condition_tolerance = 1e-4;
  bool check = true;  //!< check the conditions (check_optimality) after the solve
  //! Where the bound cuts the arc short: the exit time (s) instead of the junction search (to
  //! re-fly a solution's program); empty: searched.
  std::optional<double> arc_exit_time;
};

//! One phase of the program: kImpulse (at t = 0), kBoost (full mass flow: at launch, or where
//! the arc's flow would exceed the bound), kMaxQ (on the dynamic-pressure limit), kArc,
//! kMachHold (the Mach number held on a kink of Cd(Mach)), kCoast.
struct IndirectPhase {
  GoddardPhase kind = GoddardPhase::kArc;
  double t_start = 0, t_end = 0;
  AscentState x_start = AscentState::Zero(), x_end = AscentState::Zero();
};

//! The necessary conditions checked along the solution (docs/theory/goddard.md, "Checks").
struct OptimalityChecks {
  //! Largest |S| / (m g) on the arc (the surface residual).
  double max_surface_residual = 0;
  //! Smallest Legendre-Clebsch margin on the arc, -(S_v c / m - S_m) / g (> 0 required).
  double min_legendre_clebsch = 0;
  //! Largest |switching function| on the arc relative to lambda_v c / m (0 required).
  double max_arc_switching = 0;
  //! Smallest switching function on the boost (> 0 required), largest on the coast (< 0), both
  //! relative to lambda_v c / m at the arc; 0 where the phase is absent.
  double min_boost_switching = 0, max_coast_switching = 0;
  //! Largest |H| relative to lambda_h v (0 required), and lambda_v at the apogee relative to
  //! its value at burnout (0 required).
  double max_hamiltonian = 0, apogee_costate = 0;
  //! On the Mach holds (Cd(Mach) kinks): the largest of |v - v_k| / v_k and of how far the
  //! surface lies outside the kink's two slopes, max(0, -S_below, S_above) / (m g) (0 required).
  double max_mach_hold_residual = 0;
  //! Under a max-q limit: the largest (q - q_max) / q_max over the flight (<= 0 required) and
  //! the largest |q - q_max| / q_max on the boundary arcs (0 required); 0 without the limit.
  double max_dynamic_pressure_excess = 0, max_boundary_residual = 0;
  bool satisfied = false;
  std::string failure;  //!< the first condition that fails, in words (empty when satisfied)
};

//! One accepted step of the solution.
struct IndirectSample {
  GoddardPhase phase = GoddardPhase::kArc;
  double t = 0, h = 0, v = 0, m = 0, mass_flow = 0, thrust = 0;
  double impulse_mass = 0;  //!< on the kImpulse samples only (at t = 0, and at each jump)
};

//! The optimal program of a problem.
struct IndirectResult {
  std::vector<IndirectPhase> phases;  //!< in time order, the last the coast
  std::string structure;              //!< e.g. "impulse_arc_coast", "full_thrust_arc_coast"
  double impulse_mass = 0;            //!< propellant of the impulse at t = 0 (unbounded)
  AscentState boost_end = AscentState::Zero();  //!< state where the first boost ends
  double boost_end_time = 0;
  bool has_arc = false;
  //! End of the arc when the bound cuts it short (full flow follows to burnout); else empty.
  std::optional<double> arc_exit_time;
  double arc_mass_flow_start = 0, arc_mass_flow_end = 0;  //!< kg/s at the ends of the arc
  double arc_thrust_start = 0, arc_thrust_end = 0;        //!< N at the ends of the arc
  DirectFlight flight;      //!< burnout and apogee; flight.apogee_m is the optimum
  OptimalityChecks checks;  //!< filled by solve_indirect when settings ask for them
  int rhs_evaluations = 0;
};

//! Solves the Goddard problem from the necessary conditions; with `samples` every accepted step
//! is appended. @throw PhysicsError if the problem is invalid, the bound does not lift the rocket
//! off, or an integration fails (leaves the models, exceeds max_steps, falls back);
//! std::invalid_argument for an acceleration limit (its arcs are not built) or a max-q limit
//! without dynamics.density.
IndirectResult solve_indirect(const DirectProblem& problem, const IndirectSettings& settings = {},
                              std::vector<IndirectSample>* samples = nullptr);

//! A program of a given structure (the unknowns of solve_shooting, switching_shooting.hpp):
//! `phases` in time order, the coast after them implied. kImpulse (an unbounded problem only):
//! the speed gained at once, at constant altitude (from rest at t = 0, or a jump across a
//! Cd(Mach) kink); kBoost: the largest flow the bound and the acceleration limit allow; kArc,
//! kMaxQ, kMachHold: their feedback laws (as solve_indirect's, clipped to [0, full flow]), from
//! wherever the state is.
struct ProgramStructure {
  std::vector<GoddardPhase> phases;
  //! One for each phase but the last (which ends at burnout): the duration (s), or for kImpulse
  //! the speed gained (m/s). A phase that reaches burnout first ends the burn there.
  std::vector<double> parameters;
};

//! Flies `structure`, then the coast: its phases, flight and structure name (no checks).
//! @throw std::invalid_argument if a phase does not fit the problem (kBoost unbounded, kMaxQ
//! without the limit, kMachHold without kinks, kImpulse bounded) or a parameter is
//! negative; PhysicsError as solve_indirect, or if the last phase ends before burnout.
IndirectResult fly_structure(const DirectProblem& problem, const IndirectSettings& settings,
                             const ProgramStructure& structure,
                             std::vector<IndirectSample>* samples = nullptr);

//! A program of the indirect method on `segments` segments of constant flow, the direct method's
//! warm start (solve_direct): an impulse as a segment of 1e-4 of the burn time (as
//! goddard_warm_start), the rest of the burn in equal times, each burning the propellant the
//! program burns in it (the mass linear between the accepted steps of `result`, re-flown at
//! `settings` with its arc exit). Used where the indirect program fails its conditions (a limit
//! passed on a structure the solver does not build): the direct method starts next to it.
//! @throw std::invalid_argument if segments < 2.
std::vector<DirectSegment> indirect_warm_start(const DirectProblem& problem,
                                               const IndirectSettings& settings,
                                               const IndirectResult& result, int segments);

//! The checks of the necessary conditions along `result` (the costates integrated along it by the
//! controlled Dormand-Prince stepper).
OptimalityChecks check_optimality(const DirectProblem& problem, const IndirectResult& result,
                                  const IndirectSettings& settings = {});

}  // namespace apogee

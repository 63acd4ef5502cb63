#pragma once
// The optimal program of a structure found by the direct method: shooting on its switching
// times (docs/theory/goddard.md, "Shooting on the switching times"). Where solve_indirect does not
// build the structure (a Cd(Mach) kink under a bound or a limit, a second boundary arc), the
// direct method's segments say which phases the optimum has and roughly when they switch. The
// phases are then flown with their exact laws (fly_structure: full flow, the singular arc's and
// the boundary arcs' feedback) and the switching times are the unknowns: the apogee is
// stationary in each of them at the optimum, and Newton's method with a finite-difference
// Hessian (Eigen's symmetric eigensolver, its curvature floored) finds that point.

#include <optional>
#include <string>
#include <vector>

#include "apogee/solvers/indirect_optimal.hpp"

namespace apogee {

//! Numerical settings of the shooting.
struct ShootingSettings {
  int max_iterations = 40;
  //! Finite-difference step, times the burn time (durations) or c(h_o) (the impulse's speed).
  double step = 1e-3;
  //! The Newton step at which the search stops, in the same scaled units.
  double xtol = 1e-7;
  //! The largest step, in the same scaled units (a trust region).
  double max_step = 0.1;
  //! Integration steps a phase of a trial flight may take (IndirectSettings::max_steps, if
  //! lower): an arc that chatters across a Cd(Mach) kink fails fast instead of taking 60 ms a
  //! flight (a regular phase takes a few hundred).
  int max_steps = 5000;
  //! Stationarity required of a converged solution: the largest one-sided slope dh/dp_i that
  //! raises the apogee (forward, or minus backward) times 1 % of p_i's scale, relative to the
  //! apogee (the first-order gain of a 1 % move of one switch either way; a corner where both
  //! sides fall is stationary).
  double stationarity_tolerance = 1e-6;
};

//! The solution.
struct ShootingResult {
  ProgramStructure structure;  //!< the solved parameters
  IndirectResult program;      //!< its flight (fly_structure); program.structure names it
  //! dh/dp_i at the solution (m/s, or m per m/s for an impulse), 0 for a phase pinned at 0.
  std::vector<double> gradient;
  double stationarity = 0;  //!< as in ShootingSettings::stationarity_tolerance
  //! Under a max-q limit, the largest (q - q_max) / q_max over the accepted steps (0 without;
  //! the bound and the acceleration limit hold by construction).
  double max_dynamic_pressure_excess = 0;
  int iterations = 0, flights = 0;
  bool converged = false;  //!< stationary to ShootingSettings::stationarity_tolerance
  std::string status;      //!< how the iteration ended, in words
};

//! Newton's method on the parameters of `start` (the apogee's stationary point; a duration that
//! the gradient drives below 0 is pinned at 0 and its phase dropped).
//! @throw PhysicsError if `start` itself cannot be flown (fly_structure).
ShootingResult solve_shooting(const DirectProblem& problem, const IndirectSettings& settings,
                              const ProgramStructure& start, const ShootingSettings& shooting = {});

//! The structure of a direct solution (direct_arcs) as a start for solve_shooting: consecutive
//! segments of one kind joined into a phase ("impulse", "full_thrust" and "max_acceleration"
//! into kImpulse and kBoost, "max_q" kMaxQ, "arc" kArc, a segment within 1 % of a Cd(Mach)
//! kink's Mach number at both ends kMachHold), each lasting as long as its segments; segments
//! of no flow inside the burn dropped, and impulses after launch (a segment cannot tell a jump
//! from a short burst). `settings`: the direct method's
//! (the RK4 steps its segments are flown with).
//! @throw PhysicsError if the direct program burns nothing.
ProgramStructure structure_from_direct(const DirectProblem& problem, const DirectResult& direct,
                                       const DirectSettings& settings = {});

//! The structure of a program of solve_indirect or fly_structure (its phases but the coast, each
//! lasting as long as it did, each impulse of the speed it gave), or empty if it has none.
std::optional<ProgramStructure> structure_of(const IndirectResult& program);

}  // namespace apogee

#pragma once
// The problem as the indirect solver sees it (internal to solve_indirect, fly_structure and
// check_optimality): the problem with its scales (finite-difference steps, relaxation time), its
// limits (the mass-flow bound, the acceleration and max-q limits) and the flows they allow, the
// partials of the dynamics, and the geometry of the kinks of a Cd(Mach) table
// (docs/theory/goddard.md, "Cd(Mach) tables"). The limits and partials: indirect_context.cpp; the
// kinks: mach_kinks.cpp.

#include <cmath>
#include <cstddef>
#include <limits>

#include "apogee/solvers/indirect_optimal.hpp"

namespace apogee::indirect {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
// Within this many speed steps dv of a Cd(Mach) kink the partials are one-sided (Context).
inline constexpr double kKinkReach = 1.5;

// The problem with its scales: finite-difference steps and the relaxation time.
struct Context {
  const DirectProblem& problem;
  const IndirectSettings& settings;
  double dh = 0, dv = 0, tau = 0;
  double u_max = kInf;  // mass-flow bound
  double q_max = kInf;  // dynamic-pressure limit (Pa)
  double a_max = kInf;  // sensed-acceleration limit (m/s^2)
  mutable int evaluations = 0;

  Context(const DirectProblem& p, const IndirectSettings& s);
  // The first trial step of a phase: 1e-6 of the relaxation time's scale c/g at launch.
  double first_step() const { return 1e-6 * tau / settings.relaxation; }

  // -- Partials and flows (indirect_context.cpp) --
  // The partials at x; within kKinkReach dv of a kink of Cd(Mach) from x's side of it (the
  // central differences would blend both slopes there).
  DynamicsPartials partials(const AscentState& x) const;
  DynamicsPartials raw_partials(double h, double v, double speed_step) const;
  SurfacePoint surface(const AscentState& x) const;
  // How much more flow the bound (and the acceleration limit) allow than the boundary arc needs
  // at x (< 0: holding q would need more than the bound).
  double boundary_headroom(const AscentState& x) const;
  // The flow at the acceleration limit, (m a_max + D) / c (sensed acceleration (T - D) / m =
  // a_max), and the largest flow the bound and the limit allow (docs/theory/limits.md §3).
  double acceleration_flow(double D, double c, double m) const;
  double full_flow(double D, double c, double m) const;
  double full_flow(const AscentState& x) const;
  bool bounded() const { return std::isfinite(u_max) || std::isfinite(a_max); }
  // The bounded phase at x: kMaxAcceleration where the acceleration limit is the tighter one.
  // A tie (a bound of exactly m_o a_max at launch, where D = 0) is the limit's: there the limit's
  // flow falls as the mass does, so the limit is the tighter one from the first instant (on the
  // bound, the switching event would start on its own root and never fire).
  GoddardPhase full_phase(const AscentState& x) const;
  // The arc's feedback flow, clipped to [0, the full flow].
  double arc_flow(const DynamicsPartials& p, const AscentState& x) const;
  bool limits_q() const { return std::isfinite(q_max); }
  double dynamic_pressure(const AscentState& x) const;
  // The flow that holds q = q_max on the boundary arc (docs/theory/limits.md §3, Eq. L1); not
  // clipped: the caller compares it with the bound.
  double boundary_flow(const LocalConditions& c, const AscentState& x) const;

  // -- Cd(Mach) kinks (mach_kinks.cpp): kink k lies at v_k(h) = M_k a(h) --
  bool has_kinks() const { return !problem.dynamics.kink_mach.empty(); }
  // Kinks held on (Mach holds) and jumped across: the unbounded burn after the launch impulse or
  // the boundary arc (the bounded arcs are not joined to holds; under a max-q limit a hold or a
  // jump that passes it fails the checks, check_max_q).
  bool holds_kinks() const { return has_kinks() && !bounded(); }
  double kink_speed(std::size_t k, double h) const;
  // The kink nearest (h, v) in Mach number, and its speed v_k(h) (one evaluation of a(h)).
  struct Kink {
    std::size_t k = 0;
    double v_k = 0;
  };
  Kink nearest_kink(double h, double v) const;
  // The partials of the side `side` (+1 above, -1 below) of the kink at v_k, at speed v near it.
  DynamicsPartials one_sided_partials(double h, double v_k, int side, double v) const;
  // True where the kink nearest x is a forward one (the slope of D in v jumps up: the surface
  // above it lies below the surface below it), where an arc holds the Mach number.
  bool forward_kink(const AscentState& x) const;
  // A speed just above (or below) the kink at v_k, where an arc leaves it.
  static double beside_kink(double v_k, bool above);
  // The singular surface at (h, v_k(h), m) on the kink nearest x, from the side `side`.
  SurfacePoint kink_surface(const AscentState& x, int side) const;
  // On a Mach hold: the partials of the generalized gradient that keeps the surface at 0 on the
  // kink nearest x (docs/theory/goddard.md, Eq. G6).
  DynamicsPartials hold_partials(const AscentState& x) const;
  // The surface at a state of an arc (the arc's own side where it ends on a kink).
  SurfacePoint arc_surface(const AscentState& x) const;
  // The flow that holds M = M_k on the kink nearest x (docs/theory/goddard.md, Eq. G5). Not
  // clipped.
  double hold_flow(const LocalConditions& c, const AscentState& x) const;
};

}  // namespace apogee::indirect

// The necessary conditions checked along a solution of the indirect method (check_optimality,
// indirect_optimal.hpp; docs/theory/goddard.md, "Checks"): the costates integrated along its
// phases, the switching function's sign on each phase, H = 0, the surface residual and the
// generalized Legendre-Clebsch condition on the arc, the Mach holds, and the max-q limit.
#include "apogee/solvers/indirect_optimal.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include <fmt/format.h>

#include "costates.hpp"
#include "indirect_context.hpp"
#include "indirect_phase.hpp"

namespace apogee {
namespace {

using indirect::Augmented;
using indirect::Conditions;
using indirect::conditions_at;
using indirect::Context;
using indirect::integrate_costates;
using indirect::is_full_flow;
using indirect::kInf;
using indirect::Scales;
using indirect::scales_at;
using indirect::with_arc_costates;

// The extremes of the conditions over one phase, accumulated into `c`.
void observe_phase(const Context& ctx, GoddardPhase phase, const Augmented& y, bool after_arc,
                   const Scales& scale, OptimalityChecks& c) {
  const Conditions k = conditions_at(ctx, phase, y, scale);
  c.max_hamiltonian = std::max(c.max_hamiltonian, std::abs(k.hamiltonian));
  if (phase == GoddardPhase::kArc) {
    const AscentState x = y.head<3>();
    const DynamicsPartials p = ctx.partials(x);
    const SurfacePoint s = ctx.arc_surface(x);
    c.max_arc_switching = std::max(c.max_arc_switching, std::abs(k.switching));
    c.max_surface_residual = std::max(c.max_surface_residual, std::abs(s.S) / (x[kMass] * p.g));
    c.min_legendre_clebsch =
        std::min(c.min_legendre_clebsch, -(s.S_v * p.c / x[kMass] - s.S_m) / p.g);
  } else if (phase == GoddardPhase::kMachHold) {
    const AscentState x = y.head<3>();
    const double h = x[kAltitude];
    const double v_k = ctx.nearest_kink(h, x[kVelocity]).v_k;
    const double outside = std::max({0.0, -ctx.kink_surface(x, -1).S, ctx.kink_surface(x, 1).S});
    c.max_arc_switching = std::max(c.max_arc_switching, std::abs(k.switching));
    c.max_mach_hold_residual =
        std::max({c.max_mach_hold_residual, std::abs(x[kVelocity] - v_k) / v_k,
                  outside / (x[kMass] * ctx.problem.dynamics.gravity(h))});
  } else if (is_full_flow(phase)) {
    c.min_boost_switching = std::min(c.min_boost_switching, k.switching);
  } else if (phase == GoddardPhase::kCoast && after_arc) {
    c.max_coast_switching = std::max(c.max_coast_switching, k.switching);
  }
}

// The costates carried through an impulse from x_1 to x_2 at constant h (docs/theory/goddard.md,
// Eq. G7): lambda_v and the switching function stay, lambda_h grows by lambda_v c_h ln(m_2/m_1).
Augmented across_impulse(const Context& ctx, const Augmented& y, const AscentState& x_1,
                         const AscentState& x_2) {
  const DynamicsPartials p = ctx.partials(x_1);
  const double lambda_v = y[4];
  const double phi = lambda_v * p.c / x_1[kMass] - y[5];
  Augmented z;
  z << x_2, y[3] + lambda_v * p.c_h * std::log(x_2[kMass] / x_1[kMass]), lambda_v,
      lambda_v * p.c / x_2[kMass] - phi;
  return z;
}

// The first condition that fails, in words, or nothing.
std::string first_failure(const OptimalityChecks& c, bool has_arc, double tol) {
  // A check that is not a number would pass every comparison below.
  for (double x :
       {c.max_surface_residual, c.max_mach_hold_residual, c.min_legendre_clebsch,
        c.max_arc_switching, c.min_boost_switching, c.max_coast_switching, c.max_hamiltonian,
        c.max_dynamic_pressure_excess, c.max_boundary_residual, c.apogee_costate})
    if (std::isnan(x))
      return "a check of the conditions is not a number (the costates left the range of doubles)";
  if (c.max_surface_residual > tol)
    return fmt::format("surface residual {:.3g} on the singular arc", c.max_surface_residual);
  if (c.max_mach_hold_residual > tol)
    return fmt::format("Mach hold off its kink or outside the kink's two slopes by {:.3g}",
                       c.max_mach_hold_residual);
  if (has_arc && !(c.min_legendre_clebsch > 0.0))
    return fmt::format("generalized Legendre-Clebsch condition fails ({:.3g})",
                       c.min_legendre_clebsch);
  if (c.max_arc_switching > tol)
    return fmt::format("switching function {:.3g} on the singular arc", c.max_arc_switching);
  if (c.min_boost_switching < -tol)
    return fmt::format("switching function {:.3g} < 0 at full thrust", c.min_boost_switching);
  if (c.max_coast_switching > tol)
    return fmt::format("switching function {:.3g} > 0 on the coast", c.max_coast_switching);
  if (c.max_hamiltonian > tol)
    return fmt::format("Hamiltonian {:.3g}, not 0", c.max_hamiltonian);
  if (c.max_dynamic_pressure_excess > tol)
    return fmt::format("dynamic pressure {:.3g} above the limit (relative)",
                       c.max_dynamic_pressure_excess);
  if (c.max_boundary_residual > tol)
    return fmt::format("dynamic pressure off the limit by {:.3g} on the max-q arc",
                       c.max_boundary_residual);
  if (c.apogee_costate > tol)
    return fmt::format("costate lambda_v {:.3g} at the apogee, not 0", c.apogee_costate);
  return {};
}

// Without an arc (full flow or an impulse, then the coast): the costates from the apogee
// (lambda_h = 1, lambda_v = 0) backwards; at burnout lambda_m makes the switching function 0
// (H continuous); it must be <= 0 on the coast and >= 0 at full flow.
void check_without_arc(const Context& ctx, const IndirectResult& result, OptimalityChecks& c) {
  const IndirectPhase& coast = result.phases.back();
  Augmented y;
  y << coast.x_end, 1.0, 0.0, 0.0;
  const double c_r = ctx.problem.dynamics.exhaust_velocity(coast.x_start[kAltitude]);
  // The scales at burnout: lambda_v c / m and lambda_h v there (from a first pass).
  Augmented at_burnout = integrate_costates(ctx, GoddardPhase::kCoast, y, coast.t_end,
                                            coast.t_start, [](const Augmented&) {});
  const Scales scale{std::abs(at_burnout[4]) * c_r / ctx.problem.m_r,
                     at_burnout[3] * coast.x_start[kVelocity]};
  const double lambda_m_shift = at_burnout[4] * c_r / ctx.problem.m_r - at_burnout[5];
  y[5] = lambda_m_shift;  // lambda_m' does not involve lambda_m: a constant shift
  at_burnout = integrate_costates(
      ctx, GoddardPhase::kCoast, y, coast.t_end, coast.t_start,
      [&](const Augmented& z) { observe_phase(ctx, GoddardPhase::kCoast, z, true, scale, c); });
  // Back through the full-thrust phases before burnout (a boundary arc ends the checks: the
  // state constraint's multiplier changes the costates there).
  for (auto ph = result.phases.rbegin() + 1;
       ph != result.phases.rend() && ph->kind != GoddardPhase::kMaxQ; ++ph) {
    if (is_full_flow(ph->kind)) {
      at_burnout.head<3>() = ph->x_end;
      at_burnout = integrate_costates(
          ctx, ph->kind, at_burnout, ph->t_end, ph->t_start,
          [&](const Augmented& z) { observe_phase(ctx, ph->kind, z, false, scale, c); });
    }
  }
}

// The dynamic-pressure limit along the whole flight, each phase re-flown from its start: the
// largest excess (q - q_max) / q_max and, on boundary arcs, the largest |q - q_max| / q_max.
void check_max_q(const Context& ctx, const IndirectResult& result, OptimalityChecks& c) {
  for (const IndirectPhase& ph : result.phases) {
    if (ph.kind == GoddardPhase::kImpulse)
      continue;
    auto observe = [&](const Augmented& y) {
      const double excess = ctx.dynamic_pressure(y.head<3>()) / ctx.q_max - 1.0;
      c.max_dynamic_pressure_excess = std::max(c.max_dynamic_pressure_excess, excess);
      if (ph.kind == GoddardPhase::kMaxQ)
        c.max_boundary_residual = std::max(c.max_boundary_residual, std::abs(excess));
    };
    Augmented y;
    y << ph.x_start, 1.0, 0.0, 0.0;
    observe(y);
    integrate_costates(ctx, ph.kind, y, ph.t_start, ph.t_end, observe);
  }
}

}  // namespace

OptimalityChecks check_optimality(const DirectProblem& problem, const IndirectResult& result,
                                  const IndirectSettings& settings) {
  const Context ctx(problem, settings);
  OptimalityChecks c;
  c.min_legendre_clebsch = result.has_arc ? kInf : 0.0;
  const auto first_arc =
      std::find_if(result.phases.begin(), result.phases.end(), [](const IndirectPhase& p) {
        return p.kind == GoddardPhase::kArc || p.kind == GoddardPhase::kMachHold;
      });
  if (ctx.limits_q())
    check_max_q(ctx, result, c);
  if (first_arc == result.phases.end()) {
    check_without_arc(ctx, result, c);
    c.failure = first_failure(c, result.has_arc, settings.condition_tolerance);
    c.satisfied = c.failure.empty();
    return c;
  }
  const Augmented at_arc = with_arc_costates(ctx, first_arc->x_start);
  const Scales scale = scales_at(ctx, at_arc);
  // Backwards through the boost just before the arc (bounded thrust; not past a boundary arc).
  Augmented back = at_arc;
  for (auto ph = std::make_reverse_iterator(first_arc);
       ph != result.phases.rend() && is_full_flow(ph->kind); ++ph) {
    back.head<3>() = ph->x_end;
    back = integrate_costates(ctx, ph->kind, back, ph->t_end, ph->t_start, [&](const Augmented& y) {
      observe_phase(ctx, ph->kind, y, false, scale, c);
    });
  }
  // Forwards from the arc's start, the state reset to the solution's at each phase start.
  Augmented y = at_arc;
  double lambda_v_burnout = 0.0;
  for (auto ph = first_arc; ph != result.phases.end(); ++ph) {
    if (ph->kind == GoddardPhase::kImpulse) {  // a jump across a kink (Eq. G7)
      y = across_impulse(ctx, y, ph->x_start, ph->x_end);
      continue;
    }
    y.head<3>() = ph->x_start;
    if (ph->kind == GoddardPhase::kCoast)
      lambda_v_burnout = std::abs(y[4]);
    observe_phase(ctx, ph->kind, y, true, scale, c);
    y = integrate_costates(ctx, ph->kind, y, ph->t_start, ph->t_end, [&](const Augmented& z) {
      observe_phase(ctx, ph->kind, z, true, scale, c);
    });
  }
  c.apogee_costate = lambda_v_burnout > 0.0 ? std::abs(y[4]) / lambda_v_burnout : 0.0;
  c.failure = first_failure(c, result.has_arc, settings.condition_tolerance);
  c.satisfied = c.failure.empty();
  return c;
}

}  // namespace apogee

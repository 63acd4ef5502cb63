#pragma once
// The costates of the Goddard problem along a flight of the indirect solver (internal; for the
// junction of a bounded arc and for check_optimality): their values on the singular arc
// (docs/theory/goddard.md, Eq. G3), their equations under each phase's law (Eq. G4;
// docs/theory/limits.md §3, Eq. L2 on the acceleration limit), the switching function and the
// Hamiltonian they give, and their integration by Boost.Odeint's controlled Dormand-Prince stepper.

#include <boost/numeric/odeint.hpp>

#include "apogee/models/ascent_steppers.hpp"
#include "indirect_context.hpp"

namespace apogee::indirect {

// State and costates (h, v, m, lambda_h, lambda_v, lambda_m) for the checks and the junction.
using Augmented = AdjointState;

// The costates on the singular arc at x, scaled to lambda_h = 1 (docs/theory/goddard.md, Eq. G3:
// from H = 0 and the switching function = 0).
Augmented with_arc_costates(const Context& ctx, const AscentState& x);

// The switching function dH/du and H, both relative to lambda_h v at the arc's start (`scale`;
// lambda_v c / m equals lambda_h v / (D + m g) * c there, of the same order).
struct Conditions {
  double switching = 0, hamiltonian = 0;
};
struct Scales {
  double switching = 1, hamiltonian = 1;
};
// The scales at a state on the arc with its costates (with_arc_costates).
Scales scales_at(const Context& ctx, const Augmented& y);
Conditions conditions_at(const Context& ctx, GoddardPhase phase, const Augmented& y,
                         const Scales& scale);

// d/dt of the state and the costates under the phase's law (docs/theory/goddard.md, Eq. G4).
Augmented augmented_rate(const Context& ctx, GoddardPhase phase, const Augmented& y);

// State and costates over [t0, t1] (t1 < t0 integrates backwards) by the controlled
// Dormand-Prince stepper at the solve's tolerances; `observe(y)` sees every accepted step.
template <class Observe>
Augmented integrate_costates(const Context& ctx, GoddardPhase phase, Augmented y, double t0,
                             double t1, Observe&& observe) {
  if (t1 == t0)
    return y;
  auto rhs = [&](const Augmented& z, Augmented& dz, double) { dz = augmented_rate(ctx, phase, z); };
  boost::numeric::odeint::integrate_adaptive(
      make_adjoint_controlled(ctx.settings.atol, ctx.settings.rtol), rhs, y, t0, t1,
      1e-3 * (t1 - t0), [&](const Augmented& z, double) { observe(z); });
  return y;
}

}  // namespace apogee::indirect

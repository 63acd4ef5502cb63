// The costates along a flight of the indirect solver (costates.hpp): on the singular arc, the
// switching function and the Hamiltonian they give, and their equations under each phase's law.
#include "costates.hpp"

#include <cmath>

#include "indirect_phase.hpp"

namespace apogee::indirect {

Augmented with_arc_costates(const Context& ctx, const AscentState& x) {
  const DynamicsPartials p = ctx.partials(x);
  const double m = x[kMass];
  const double lambda_v = x[kVelocity] / (p.D / m + p.g);
  Augmented y;
  y << x, 1.0, lambda_v, lambda_v * p.c / m;
  return y;
}

Scales scales_at(const Context& ctx, const Augmented& y) {
  return {y[4] * ctx.problem.dynamics.exhaust_velocity(y[kAltitude]) / y[kMass],
          y[3] * y[kVelocity]};
}
Conditions conditions_at(const Context& ctx, GoddardPhase phase, const Augmented& y,
                         const Scales& scale) {
  const AscentState x = y.head<3>();
  const DynamicsPartials p = ctx.partials(x);
  const double u = phase_flow(ctx, phase, p, x);
  const double m = x[kMass], v = x[kVelocity];
  const double lh = y[3], lv = y[4], lm = y[5];
  const double phi = lv * p.c / m - lm;
  const double a = (u * p.c - p.D) / m - p.g;
  const double H = lh * v + lv * a - lm * u;
  return {phi / scale.switching, H / scale.hamiltonian};
}

// docs/theory/goddard.md, Eq. G4.
Augmented augmented_rate(const Context& ctx, GoddardPhase phase, const Augmented& y) {
  const AscentState x = y.head<3>();
  const DynamicsPartials p =
      phase == GoddardPhase::kMachHold ? ctx.hold_partials(x) : ctx.partials(x);
  const double u = phase_flow(ctx, phase, p, x);
  const double m = x[kMass];
  const double lh = y[3], lv = y[4];
  Augmented dy;
  dy.head<3>() = ascent_rate(x, {p.c, std::nan(""), p.D, p.g}, {u * p.c, u});
  dy[3] = -lv * ((u * p.c_h - p.D_h) / m - p.g_h);
  dy[4] = -lh + lv * p.D_v / m;
  dy[5] = lv * (u * p.c - p.D) / (m * m);
  if (phase == GoddardPhase::kMaxAcceleration) {
    // On the mixed constraint u = u_a(x) = (m a_max + D) / c the costates carry its multiplier,
    // the switching function phi (docs/theory/limits.md §3, Eq. L2): lambda' = -H_x - phi du_a/dx.
    const double phi = lv * p.c / m - y[5];
    dy[3] -= phi * (p.D_h / p.c - u * p.c_h / p.c);
    dy[4] -= phi * p.D_v / p.c;
    dy[5] -= phi * ctx.a_max / p.c;
  }
  return dy;
}

}  // namespace apogee::indirect

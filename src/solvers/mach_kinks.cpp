// The geometry of the kinks of a Cd(Mach) table for the indirect solver (Context,
// indirect_context.hpp; docs/theory/goddard.md, "Cd(Mach) tables"): where the kinks lie, the
// partials and the singular surface from either side of one, and the flow that holds the Mach
// number on one (the Mach hold).
#include "indirect_context.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

namespace apogee::indirect {
namespace {

// Where an arc leaves a kink, its speed is set this far (relative) to the arc's side.
constexpr double kKinkNudge = 1e-9;
// A state this close to a kink (relative speed) is on it for the checks (Context::arc_surface).
constexpr double kKinkBand = 1e-6;

}  // namespace

double Context::kink_speed(std::size_t k, double h) const {
  return problem.dynamics.kink_mach[k] * problem.dynamics.speed_of_sound(h);
}

Context::Kink Context::nearest_kink(double h, double v) const {
  const double a = problem.dynamics.speed_of_sound(h);
  const double mach = v / a;
  const std::vector<double>& rows = problem.dynamics.kink_mach;
  std::size_t best = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    if (std::abs(rows[k] - mach) < std::abs(rows[best] - mach))
      best = k;
  }
  return {best, rows[best] * a};
}

// Taken at v_1 = v_k + side kKinkReach dv and v_2 = v_k + 2 side kKinkReach dv, where the
// differences stay on that side, and carried to v along the side's smooth D by Taylor's
// formula to second order (D_vvv and D_hvv from the two points; exact for a drag cubic in v,
// as a Cd linear in the Mach number makes it).
DynamicsPartials Context::one_sided_partials(double h, double v_k, int side, double v) const {
  const double v_1 = v_k + side * kKinkReach * dv;
  const double v_2 = v_1 + side * kKinkReach * dv;
  DynamicsPartials p = raw_partials(h, v_1, dv);
  const DynamicsPartials p_2 = raw_partials(h, v_2, dv);
  const double D_vvv = (p_2.D_vv - p.D_vv) / (v_2 - v_1);
  const double D_hvv = (p_2.D_hv - p.D_hv) / (v_2 - v_1);
  const double e = v - v_1;
  p.D = problem.dynamics.drag(h, v);
  p.D_v += e * p.D_vv + 0.5 * e * e * D_vvv;
  p.D_h += e * p.D_hv + 0.5 * e * e * D_hvv;
  p.D_vv += e * D_vvv;
  p.D_hv += e * D_hvv;
  return p;
}

bool Context::forward_kink(const AscentState& x) const {
  return kink_surface(x, 1).S < kink_surface(x, -1).S;
}

double Context::beside_kink(double v_k, bool above) {
  return v_k * (1.0 + (above ? kKinkNudge : -kKinkNudge));
}

SurfacePoint Context::kink_surface(const AscentState& x, int side) const {
  const double h = x[kAltitude];
  const double v_k = nearest_kink(h, x[kVelocity]).v_k;
  return singular_surface(one_sided_partials(h, v_k, side, v_k), v_k, x[kMass]);
}

// w (below) + (1 - w) (above) with w = S_above / (S_above - S_below) (docs/theory/goddard.md, Eq.
// G6); w in [0, 1] on a hold that satisfies the conditions.
DynamicsPartials Context::hold_partials(const AscentState& x) const {
  const double h = x[kAltitude], v = x[kVelocity], m = x[kMass];
  const double v_k = nearest_kink(h, v).v_k;
  const DynamicsPartials lo = one_sided_partials(h, v_k, -1, v),
                         hi = one_sided_partials(h, v_k, 1, v);
  const double s_lo = singular_surface(lo, v, m).S, s_hi = singular_surface(hi, v, m).S;
  const double w = s_hi / (s_hi - s_lo);
  auto mix = [w](double below, double above) { return w * below + (1.0 - w) * above; };
  DynamicsPartials p = hi;
  p.D_v = mix(lo.D_v, hi.D_v);
  p.D_h = mix(lo.D_h, hi.D_h);
  p.D_vv = mix(lo.D_vv, hi.D_vv);
  p.D_hv = mix(lo.D_hv, hi.D_hv);
  return p;
}

// An arc that ends on a kink ends on it only to within the event's location, possibly just
// across it: within kKinkBand of a kink, the side nearer to 0 (the arc's own, the other lies at
// least the jump of S away).
SurfacePoint Context::arc_surface(const AscentState& x) const {
  if (has_kinks()) {
    const double h = x[kAltitude], v = x[kVelocity];
    const double v_k = nearest_kink(h, v).v_k;
    if (std::abs(v - v_k) <= kKinkBand * v_k) {
      const SurfacePoint below = kink_surface(x, -1), above = kink_surface(x, 1);
      return std::abs(below.S) < std::abs(above.S) ? below : above;
    }
  }
  return surface(x);
}

// docs/theory/goddard.md, Eq. G5: dv/dt = M_k a_h v - (v - v_k) / tau and u c = D + m (g + dv/dt);
// a_h by central differences at dh / 1000 (a's slope jumps at a standard atmosphere's layers).
double Context::hold_flow(const LocalConditions& c, const AscentState& x) const {
  const double h = x[kAltitude], v = x[kVelocity];
  const Kink kink = nearest_kink(h, v);
  const auto& a = problem.dynamics.speed_of_sound;
  const double step = 1e-3 * dh;
  const double a_h = (a(h + step) - a(h - step)) / (2.0 * step);
  const double M_k = problem.dynamics.kink_mach[kink.k];
  const double dv_dt = M_k * a_h * v - (v - kink.v_k) / tau;
  return (c.drag_N + x[kMass] * (c.gravity_m_s2 + dv_dt)) / c.exhaust_velocity_m_s;
}

}  // namespace apogee::indirect

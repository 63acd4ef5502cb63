// The singular surface of the Goddard problem for any smooth dynamics (indirect_optimal.hpp;
// docs/theory/goddard.md, "General models: the singular surface"): the partials of the dynamics by
// central differences, the surface S(h, v, m) with its gradient (Eq. G1), and the feedback mass
// flow that holds it (Eq. G2).
#include "apogee/solvers/indirect_optimal.hpp"

namespace apogee {

DynamicsPartials partials_by_differences(const AscentDynamics& d, double h, double v, double dh,
                                         double dv) {
  DynamicsPartials p;
  const double d0 = d.drag(h, v);
  const double d_hp = d.drag(h + dh, v), d_hm = d.drag(h - dh, v);
  const double d_vp = d.drag(h, v + dv), d_vm = d.drag(h, v - dv);
  p.D = d0;
  p.D_h = (d_hp - d_hm) / (2.0 * dh);
  p.D_v = (d_vp - d_vm) / (2.0 * dv);
  p.D_vv = (d_vp - 2.0 * d0 + d_vm) / (dv * dv);
  p.D_hv = (d.drag(h + dh, v + dv) - d.drag(h + dh, v - dv) - d.drag(h - dh, v + dv) +
            d.drag(h - dh, v - dv)) /
           (4.0 * dh * dv);
  p.g = d.gravity(h);
  p.g_h = (d.gravity(h + dh) - d.gravity(h - dh)) / (2.0 * dh);
  const double c_p = d.exhaust_velocity(h + dh), c_m = d.exhaust_velocity(h - dh);
  p.c = d.exhaust_velocity(h);
  p.c_h = (c_p - c_m) / (2.0 * dh);
  p.c_hh = (c_p - 2.0 * p.c + c_m) / (dh * dh);
  return p;
}

// docs/theory/goddard.md, Eq. G1 and its gradient: S = m A(h, v) + B(h, v).
SurfacePoint singular_surface(const DynamicsPartials& p, double v, double m) {
  const double A = p.g - v * v * p.c_h / p.c;
  const double B = p.D - v * p.D_v - v * p.D / p.c;
  const double A_h = p.g_h - v * v * (p.c_hh / p.c - p.c_h * p.c_h / (p.c * p.c));
  const double A_v = -2.0 * v * p.c_h / p.c;
  const double B_h = p.D_h - v * p.D_hv - v * p.D_h / p.c + v * p.D * p.c_h / (p.c * p.c);
  const double B_v = -v * p.D_vv - p.D / p.c - v * p.D_v / p.c;
  return {m * A + B, m * A_h + B_h, m * A_v + B_v, A};
}

// docs/theory/goddard.md, Eq. G2: dS/dt = S_h v + S_v (u c - D - m g) / m - S_m u = -S / tau.
double singular_mass_flow(const DynamicsPartials& p, const SurfacePoint& s, double v, double m,
                          double tau) {
  const double relax = tau > 0.0 ? s.S / tau : 0.0;
  return (s.S_v * (p.D + m * p.g) / m - s.S_h * v - relax) / (s.S_v * p.c / m - s.S_m);
}

}  // namespace apogee

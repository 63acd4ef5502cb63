// The optimal program of the paper's model under a dynamic-pressure limit, in closed form
// (goddard_max_q.hpp, docs/theory/limits.md §3), and its samples.

#include "apogee/paper/goddard_max_q.hpp"

#include <cmath>
#include <stdexcept>

#include "apogee/core/roots.hpp"
#include "apogee/paper/coast.hpp"

namespace apogee {

std::optional<GoddardMaxQ> solve_goddard_max_q(const PaperModel& m, double rho, double q_max) {
  if (!(rho > 0.0) || !(q_max > 0.0)) {
    throw std::invalid_argument("solve_goddard_max_q: rho and q_max must be > 0");
  }
  const double v_l = std::sqrt(2.0 * q_max / rho);
  const GoddardResult free = solve_goddard(m);
  if (free.boost_end.v <= v_l) {
    return std::nullopt;  // the unconstrained program's fastest point is within the limit
  }
  GoddardMaxQ r;
  r.q_max_Pa = q_max;
  r.v_limit_m_s = v_l;
  const double m_1 = m.m_o * std::exp(-v_l / m.v_j);  // the impulse onto the limit
  r.impulse_mass = m.m_o - m_1;
  r.boundary_start_m = m_1;
  // The boundary arc: T = K v_l^2 + m g, so m(t) = (m_1 + A) exp(-g t / v_j) - A, A = K v_l^2 / g.
  const double a = m.K * v_l * v_l / m.g;
  const double m_j = goddard_surface_mass(m, v_l);  // K v_l^2 (1 + v_l / v_j) / g
  r.has_arc = m_j > m.m_r;
  r.boundary_end_m = r.has_arc ? m_j : m.m_r;
  r.boundary_end_t = -m.v_j / m.g * std::log((r.boundary_end_m + a) / (m_1 + a));
  r.boundary_end_h = v_l * r.boundary_end_t;
  r.burnout = {r.boundary_end_t, v_l, r.boundary_end_h};
  if (r.has_arc) {
    const GoddardArc arc(m, r.boundary_end_t, v_l, r.boundary_end_h);
    auto f = [&](double v) { return arc.mass_at_velocity(v) - m.m_r; };
    const double v_r = solve_bracketed(f, 1e-12 * v_l, v_l).root();
    r.burnout = {arc.time_at_velocity(v_r), v_r, arc.altitude_at_velocity(v_r)};
  }
  r.trajectory = with_coast(m, r.burnout);
  return r;
}

std::vector<GoddardSample> sample_goddard_max_q(const PaperModel& m, const GoddardMaxQ& r,
                                                int points, int coast_points) {
  std::vector<GoddardSample> out;
  const double v_l = r.v_limit_m_s;
  GoddardSample s;
  s.m = m.m_o;
  s.phase = GoddardPhase::kImpulse;
  s.impulse_mass = r.impulse_mass;
  out.push_back(s);
  const double m_1 = m.m_o - r.impulse_mass;
  const double a = m.K * v_l * v_l / m.g;
  for (int i = 0; i <= points; ++i) {  // the boundary arc
    GoddardSample b;
    b.t = r.boundary_end_t * i / points;
    b.m = i == points ? r.boundary_end_m : (m_1 + a) * std::exp(-m.g * b.t / m.v_j) - a;
    b.thrust = m.K * v_l * v_l + b.m * m.g;
    b.mass_flow = b.thrust / m.v_j;
    b.v = v_l;
    b.h = v_l * b.t;
    b.phase = GoddardPhase::kMaxQ;
    out.push_back(b);
  }
  if (r.has_arc) {
    const GoddardArc arc(m, r.boundary_end_t, v_l, r.boundary_end_h);
    for (int i = 1; i <= points; ++i) {  // the singular arc, evenly in v
      GoddardSample c;
      c.v = v_l + (r.burnout.v_r - v_l) * i / points;
      c.t = arc.time_at_velocity(c.v);
      c.m = i == points ? m.m_r : arc.mass_at_velocity(c.v);
      c.h = arc.altitude_at_velocity(c.v);
      c.thrust = goddard_arc_thrust(m, c.v);
      c.mass_flow = c.thrust / m.v_j;
      c.phase = GoddardPhase::kArc;
      out.push_back(c);
    }
  }
  const Coast coast(m.k_r(), m.g, r.burnout.v_r);
  const double tau_a = coast.time_to_apogee();
  for (int i = 1; i <= coast_points; ++i) {
    GoddardSample c;
    const double tau = tau_a * i / coast_points;
    const bool last = i == coast_points;
    c.t = r.burnout.t_r + tau;
    c.m = m.m_r;
    c.v = last ? 0.0 : coast.velocity(tau);
    c.h = r.burnout.h_r + (last ? coast.height() : coast.height_at(tau));
    c.phase = GoddardPhase::kCoast;
    out.push_back(c);
  }
  return out;
}

}  // namespace apogee

// The problems the solvers share (ascent_problem.hpp): the paper's dynamics and problem, the COPS
// Goddard rocket, the problem's checks, and the local conditions of the equation of motion.
#include "apogee/solvers/ascent_problem.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"
#include "apogee/models/liftoff.hpp"

namespace apogee {

AscentDynamics paper_dynamics(const PaperModel& model) {
  const double K = model.K, g = model.g, c = model.v_j;
  AscentDynamics d;
  d.drag = [K](double, double v) { return K * v * std::abs(v); };
  d.gravity = [g](double) { return g; };
  d.exhaust_velocity = [c](double) { return c; };
  return d;
}

DirectProblem paper_direct_problem(const PaperModel& model, std::optional<double> max_thrust) {
  DirectProblem p;
  p.dynamics = paper_dynamics(model);
  p.m_o = model.m_o;
  p.m_r = model.m_r;
  p.h_o = 0.0;
  if (max_thrust) {
    p.max_mass_flow = *max_thrust / model.v_j;
  }
  return p;
}

DirectProblem cops_goddard_problem() {
  // COPS 3.0 (Dolan, More, Munson 2004), problem 10 "Goddard rocket": h_0 = v_0... = 1 units,
  // T_c = 3.5, h_c = 500, v_c = 620, m_c = 0.6, c = 0.5 sqrt(g_0 h_0), D_c = 0.5 v_c m_0 / g_0,
  // T_max = T_c m_0 g_0.
  constexpr double h_0 = 1.0, m_0 = 1.0, g_0 = 1.0;
  constexpr double T_c = 3.5, h_c = 500.0, v_c = 620.0, m_c = 0.6;
  const double c = 0.5 * std::sqrt(g_0 * h_0);
  constexpr double D_c = 0.5 * v_c * m_0 / g_0;
  DirectProblem p;
  p.dynamics.drag = [](double h, double v) {
    return D_c * v * std::abs(v) * std::exp(-h_c * (h - h_0) / h_0);
  };
  p.dynamics.gravity = [](double h) { return g_0 * (h_0 / h) * (h_0 / h); };
  p.dynamics.exhaust_velocity = [c](double) { return c; };
  p.m_o = m_0;
  p.m_r = m_c * m_0;
  p.h_o = h_0;
  p.max_mass_flow = T_c * m_0 * g_0 / c;
  return p;
}

void check_problem(const DirectProblem& p) {
  if (!(p.m_o > p.m_r && p.m_r > 0.0 && std::isfinite(p.m_o) && std::isfinite(p.h_o))) {
    throw PhysicsError(fmt::format("direct Goddard problem needs m_o > m_r > 0 (m_o {}, m_r {})",
                                   value_text(p.m_o), value_text(p.m_r)));
  }
  if (!p.dynamics.drag || !p.dynamics.gravity || !p.dynamics.exhaust_velocity) {
    throw std::invalid_argument("direct Goddard problem: every dynamics function must be set");
  }
  if (p.max_mass_flow) {
    check_liftoff(*p.max_mass_flow * p.dynamics.exhaust_velocity(p.h_o),
                  p.m_o * p.dynamics.gravity(p.h_o),
                  fmt::format("the mass-flow bound {}", *p.max_mass_flow));
  }
}

LocalConditions local_conditions(const AscentDynamics& d, const AscentState& x) {
  if (!x.allFinite()) {
    throw PhysicsError(
        "the direct method's flight became non-finite: its fixed RK4 steps cannot follow these "
        "dynamics (a drag or a thrust beyond what a step of the segment can integrate)");
  }
  const double h = x[kAltitude];
  return {d.exhaust_velocity(h), std::nan(""), d.drag(h, x[kVelocity]), d.gravity(h)};
}

}  // namespace apogee

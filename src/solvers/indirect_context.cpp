// The indirect solver's problem with its scales (indirect_context.hpp): the partials of the
// dynamics at a state, and the flows the bound and the limits allow or need.
#include "indirect_context.hpp"

#include <algorithm>
#include <cmath>

namespace apogee::indirect {
namespace {

// Relative tie between the acceleration limit's flow and the bound (Context::full_phase).
constexpr double kFullFlowTie = 1e-12;

}  // namespace

Context::Context(const DirectProblem& p, const IndirectSettings& s)
    : problem(p),
      settings(s),
      u_max(p.max_mass_flow.value_or(kInf)),
      q_max(p.max_dynamic_pressure_Pa.value_or(kInf)),
      a_max(p.max_acceleration_m_s2.value_or(kInf)) {
  const double c = p.dynamics.exhaust_velocity(p.h_o), g = p.dynamics.gravity(p.h_o);
  dh = s.fd_length * c * c / g;
  dv = s.fd_speed * c;
  tau = s.relaxation * c / g;
}

DynamicsPartials Context::partials(const AscentState& x) const {
  ++evaluations;
  const double h = x[kAltitude], v = x[kVelocity];
  if (has_kinks()) {
    const double v_k = nearest_kink(h, v).v_k;
    if (std::abs(v - v_k) < kKinkReach * dv)
      return one_sided_partials(h, v_k, v >= v_k ? 1 : -1, v);
  }
  return raw_partials(h, v, dv);
}

DynamicsPartials Context::raw_partials(double h, double v, double speed_step) const {
  const AscentDynamics& d = problem.dynamics;
  return d.partials ? d.partials(h, v, dh, speed_step)
                    : partials_by_differences(d, h, v, dh, speed_step);
}

SurfacePoint Context::surface(const AscentState& x) const {
  return singular_surface(partials(x), x[kVelocity], x[kMass]);
}

double Context::boundary_headroom(const AscentState& x) const {
  const LocalConditions c = local_conditions(problem.dynamics, x);
  return full_flow(c.drag_N, c.exhaust_velocity_m_s, x[kMass]) - boundary_flow(c, x);
}

double Context::acceleration_flow(double D, double c, double m) const {
  return (m * a_max + D) / c;
}

double Context::full_flow(double D, double c, double m) const {
  return std::min(u_max, acceleration_flow(D, c, m));
}

double Context::full_flow(const AscentState& x) const {
  const LocalConditions c = local_conditions(problem.dynamics, x);
  return full_flow(c.drag_N, c.exhaust_velocity_m_s, x[kMass]);
}

GoddardPhase Context::full_phase(const AscentState& x) const {
  if (!std::isfinite(a_max))
    return GoddardPhase::kBoost;
  const LocalConditions c = local_conditions(problem.dynamics, x);
  return acceleration_flow(c.drag_N, c.exhaust_velocity_m_s, x[kMass]) <=
                 u_max * (1.0 + kFullFlowTie)
             ? GoddardPhase::kMaxAcceleration
             : GoddardPhase::kBoost;
}

double Context::arc_flow(const DynamicsPartials& p, const AscentState& x) const {
  const SurfacePoint s = singular_surface(p, x[kVelocity], x[kMass]);
  return std::clamp(singular_mass_flow(p, s, x[kVelocity], x[kMass], tau), 0.0,
                    full_flow(p.D, p.c, x[kMass]));
}

double Context::dynamic_pressure(const AscentState& x) const {
  return 0.5 * problem.dynamics.density(x[kAltitude]) * x[kVelocity] * x[kVelocity];
}

// docs/theory/limits.md §3, Eq. L1: dq/dt = 1/2 rho_h v^3 + rho v dv/dt = -(q - q_max) / tau, so
// dv/dt = -(rho_h v^2 / (2 rho)) - (q - q_max) / (tau rho v) and u c = D + m (g + dv/dt).
// rho_h by central differences at a step of dh / 1000 (millimetres): the density's slope
// jumps at the layers of a standard atmosphere, and a wider difference there blends both
// sides over 2 dh, which lifted q by 2e-5 of the limit across 11 km (measured).
double Context::boundary_flow(const LocalConditions& c, const AscentState& x) const {
  const double h = x[kAltitude], v = x[kVelocity];
  const auto& rho = problem.dynamics.density;
  const double step = 1e-3 * dh;
  const double r = rho(h), r_h = (rho(h + step) - rho(h - step)) / (2.0 * step);
  const double q = 0.5 * r * v * v;
  const double dv_dt = -r_h * v * v / (2.0 * r) - (q - q_max) / (tau * r * v);
  return std::max(0.0, (c.drag_N + x[kMass] * (c.gravity_m_s2 + dv_dt)) / c.exhaust_velocity_m_s);
}

}  // namespace apogee::indirect

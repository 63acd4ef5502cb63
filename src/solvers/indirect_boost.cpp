// The start of the indirect solver's burn (indirect_boost.hpp): the ends of the launch impulse,
// the impulse itself (onto the surface or the max-q limit), and full flow and the boundary arcs
// until the singular surface.
#include "indirect_boost.hpp"

#include <cmath>
#include <cstddef>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/roots.hpp"

namespace apogee::indirect {

std::vector<ImpulseEnd> impulse_ends(const Context& ctx) {
  const DirectProblem& p = ctx.problem;
  const double c = p.dynamics.exhaust_velocity(p.h_o);
  auto state = [&](double v0) { return AscentState(p.h_o, v0, p.m_o * std::exp(-v0 / c)); };
  auto G = [&](double v0) { return ctx.surface(state(v0)).S; };
  const double v_max = c * std::log(p.m_o / p.m_r);
  const double g_max = G(v_max);
  if (!ctx.holds_kinks()) {
    if (g_max >= 0.0)
      return {{v_max, false, -1}};
    return {{solve_bracketed(G, 0.0, v_max).root(), true, -1}};
  }
  std::vector<ImpulseEnd> out;
  double lo = 0.0, g_lo = G(0.0);
  for (std::size_t k = 0; k < p.dynamics.kink_mach.size(); ++k) {
    const double v_k = ctx.kink_speed(k, p.h_o);
    if (!(v_k < v_max))
      break;
    const AscentState x_k = state(v_k);
    const double g_below = ctx.kink_surface(x_k, -1).S, g_above = ctx.kink_surface(x_k, 1).S;
    if (g_lo > 0.0 && g_below < 0.0)
      out.push_back({solve_bracketed(G, lo, v_k, g_lo, g_below).root(), true, -1});
    if (g_below >= 0.0 && g_above < 0.0)
      out.push_back({v_k, true, static_cast<int>(k)});
    lo = v_k;
    g_lo = g_above;
  }
  if (g_lo > 0.0 && g_max < 0.0)
    out.push_back({solve_bracketed(G, lo, v_max, g_lo, g_max).root(), true, -1});
  if (g_max >= 0.0)
    out.push_back({v_max, false, -1});
  return out;
}

namespace {

// The impulse at t = 0: onto the surface, or onto the limit speed v_l = sqrt(2 q_max /
// rho(h_o)) where the surface lies beyond it (`on_limit`). True when the surface was reached.
bool impulse_phase(PhaseIntegrator& f, const ImpulseEnd& end, bool& on_limit) {
  const Context& ctx = f.ctx;
  const DirectProblem& problem = ctx.problem;
  const bool reaches_surface = end.reaches_surface;
  const double c_o = problem.dynamics.exhaust_velocity(problem.h_o);
  AscentState x = reaches_surface
                      ? AscentState(problem.h_o, end.v0, problem.m_o * std::exp(-end.v0 / c_o))
                      : AscentState(problem.h_o, end.v0, problem.m_r);
  on_limit = ctx.limits_q() && ctx.dynamic_pressure(x) > ctx.q_max;
  if (on_limit) {
    const double v_l = std::sqrt(2.0 * ctx.q_max / problem.dynamics.density(problem.h_o));
    const double c = problem.dynamics.exhaust_velocity(problem.h_o);
    x = AscentState(problem.h_o, v_l, problem.m_o * std::exp(-v_l / c));
  }
  f.impulse(x);  // from (h_o, 0, m_o) at t = 0
  f.result.impulse_mass = problem.m_o - x[kMass];
  return reaches_surface;
}

}  // namespace

bool fly_boost(PhaseIntegrator& f, const ImpulseEnd& end) {
  const Context& ctx = f.ctx;
  const double m_r = ctx.problem.m_r;
  GoddardPhase phase = GoddardPhase::kBoost;
  if (!ctx.bounded()) {
    bool on_limit = false;
    const bool reaches_surface = impulse_phase(f, end, on_limit);
    if (!on_limit)
      return reaches_surface;
    phase = GoddardPhase::kMaxQ;
  }
  const Event on_surface = [&ctx](const AscentState& y, double) { return ctx.surface(y).S; };
  const Event burnt_out = [m_r](const AscentState& y, double) { return y[kMass] - m_r; };
  const Event below_limit = [&ctx](const AscentState& y, double) {
    return ctx.q_max - ctx.dynamic_pressure(y);
  };
  const Event within_bound = [&ctx](const AscentState& y, double) {
    return ctx.boundary_headroom(y);
  };
  for (int switches = 0;; ++switches) {
    std::vector<Event> events = {on_surface, burnt_out};
    if (phase == GoddardPhase::kBoost && ctx.limits_q())
      events.push_back(below_limit);
    if (phase == GoddardPhase::kMaxQ && ctx.bounded())
      events.push_back(within_bound);
    const PhaseEnd e = phase == GoddardPhase::kBoost ? f.full_flow(events) : f.fly(phase, events);
    if (e.event < 2)
      return e.event == 0;
    if (switches > 16) {
      throw PhysicsError(fmt::format(
          "the optimal program switches between full thrust and the max-q limit more than 16 "
          "times before t = {} s",
          f.t));
    }
    phase = phase == GoddardPhase::kBoost ? GoddardPhase::kMaxQ : GoddardPhase::kBoost;
  }
}

}  // namespace apogee::indirect

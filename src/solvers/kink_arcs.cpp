// The singular arc across the kinks of a Cd(Mach) table (kink_arcs.hpp): the arc's events at
// the kinks, the Mach holds, and the jumps across backward kinks where Eq. G7 holds.
#include "kink_arcs.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/roots.hpp"

namespace apogee::indirect {
namespace {

// The jump across backward kink k from x on the arc below it (docs/theory/goddard.md, Eq. G7): an
// impulse at constant h to the surface above the kink (before the next kink), and the
// Hamiltonian after it relative to lambda_h v at x. Through an impulse lambda_v and the
// switching function stay, and lambda_h grows by lambda_v c_h ln(m_2 / m_1); H = 0 before it
// (Eq. G3), so the arc jumps where H after it is 0 too. Empty where no such surface is in reach.
struct Jump {
  AscentState to = AscentState::Zero();
  double hamiltonian = 0;
};
std::optional<Jump> jump_across(const Context& ctx, const AscentState& x, std::size_t k) {
  const double h = x[kAltitude], v_1 = x[kVelocity], m_1 = x[kMass];
  const DynamicsPartials p_1 = ctx.partials(x);
  auto state = [&](double v) { return AscentState(h, v, m_1 * std::exp(-(v - v_1) / p_1.c)); };
  const double v_k = ctx.kink_speed(k, h);
  const double v_max = v_1 + p_1.c * std::log(m_1 / ctx.problem.m_r);
  const std::vector<double>& kinks = ctx.problem.dynamics.kink_mach;
  const double v_next = k + 1 < kinks.size() ? ctx.kink_speed(k + 1, h) : kInf;
  if (!(v_k < v_max))
    return std::nullopt;
  const double v_hi = std::min(v_max, v_next);
  const double g_lo = ctx.kink_surface(state(v_k), 1).S;
  const double g_hi =
      v_hi == v_max ? ctx.surface(state(v_hi)).S : ctx.kink_surface(state(v_hi), -1).S;
  if (!(g_lo > 0.0 && g_hi < 0.0))
    return std::nullopt;
  auto G = [&](double v) { return ctx.surface(state(v)).S; };
  const AscentState x_2 = state(solve_bracketed(G, v_k, v_hi, g_lo, g_hi).root());
  const DynamicsPartials p_2 = ctx.partials(x_2);
  const double lambda_v = v_1 / (p_1.D / m_1 + p_1.g);
  const double lambda_h = 1.0 + lambda_v * p_1.c_h * std::log(x_2[kMass] / m_1);
  const double H = lambda_h * x_2[kVelocity] - lambda_v * (p_2.D / x_2[kMass] + p_2.g);
  return Jump{x_2, H / v_1};
}

// The backward kink just above an arc at x (the next kink up, if the slope of D falls there).
std::optional<std::size_t> backward_kink_above(const Context& ctx, const AscentState& x) {
  const std::vector<double>& kinks = ctx.problem.dynamics.kink_mach;
  for (std::size_t k = 0; k < kinks.size(); ++k) {
    const double v_k = ctx.kink_speed(k, x[kAltitude]);
    if (v_k > x[kVelocity]) {
      AscentState at = x;
      at[kVelocity] = v_k;
      if (ctx.kink_surface(at, 1).S > ctx.kink_surface(at, -1).S)
        return k;
      return std::nullopt;
    }
  }
  return std::nullopt;
}

}  // namespace

void burn_across_kinks(PhaseIntegrator& f, int kink) {
  const Context& ctx = f.ctx;
  AscentState& x = f.x;  // where each phase starts, set beside a kink or on it between them
  const double m_r = ctx.problem.m_r;
  const Event burnt_out = [m_r](const AscentState& y, double) { return y[kMass] - m_r; };
  GoddardPhase phase = kink >= 0 ? GoddardPhase::kMachHold : GoddardPhase::kArc;
  for (int switches = 0;; ++switches) {
    std::vector<Event> events = {burnt_out};
    const std::size_t kink_events = ctx.problem.dynamics.kink_mach.size();
    std::optional<std::size_t> backward;
    if (phase == GoddardPhase::kArc) {
      for (std::size_t k = 0; k < kink_events; ++k) {
        const double side = x[kVelocity] >= ctx.kink_speed(k, x[kAltitude]) ? 1.0 : -1.0;
        events.emplace_back([&ctx, k, side](const AscentState& y, double) {
          return side * (y[kVelocity] - ctx.kink_speed(k, y[kAltitude]));
        });
      }
      // Below a backward kink: the jump where the Hamiltonian after it is 0 (Eq. G7).
      backward = backward_kink_above(ctx, x);
      if (backward) {
        events.emplace_back([&ctx, k = *backward](const AscentState& y, double) {
          const std::optional<Jump> j = jump_across(ctx, y, k);
          return j ? -j->hamiltonian : 1.0;
        });
      }
    } else {
      events.emplace_back(
          [&ctx](const AscentState& y, double) { return -ctx.kink_surface(y, 1).S; });
      events.emplace_back(
          [&ctx](const AscentState& y, double) { return ctx.kink_surface(y, -1).S; });
    }
    const PhaseEnd e = f.fly(phase, events);
    if (e.event == 0)
      return;
    if (switches > 32) {
      throw PhysicsError(fmt::format(
          "the optimal program switches between arcs and Mach holds more than 32 times before "
          "t = {} s",
          f.t));
    }
    if (phase == GoddardPhase::kArc && backward && e.event == 1 + kink_events) {
      const std::optional<Jump> jump = jump_across(ctx, x, *backward);
      if (!jump)
        throw PhysicsError(
            fmt::format("the jump across a Cd(Mach) kink at t = {} s has no end", f.t));
      f.impulse(jump->to);
      continue;
    }
    const double v_k = ctx.nearest_kink(x[kAltitude], x[kVelocity]).v_k;
    if (phase == GoddardPhase::kMachHold) {  // onto the arc above (event 1) or below (event 2)
      x[kVelocity] = Context::beside_kink(v_k, e.event == 1);
      phase = GoddardPhase::kArc;
    } else if (ctx.forward_kink(x)) {  // held
      x[kVelocity] = v_k;
      phase = GoddardPhase::kMachHold;
    } else {  // a backward kink: the arc goes on across it
      x[kVelocity] =
          Context::beside_kink(v_k, x[kVelocity] > f.result.phases.back().x_start[kVelocity]);
    }
  }
}

}  // namespace apogee::indirect

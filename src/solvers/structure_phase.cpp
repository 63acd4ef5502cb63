// One phase of a program of given structure (structure_phase.hpp): the law it flies at a state
// under the max-q limit, the switches out of a law and the law after each, and the phase flown
// through them.
#include "structure_phase.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include <fmt/format.h>

#include "apogee/core/error.hpp"

namespace apogee::indirect {
namespace {

// A phase starts below the singular surface where S > this m g.
constexpr double kSurfaceBand = 1e-6;
// A phase reaches the max-q limit where q passes it by this much (relative).
constexpr double kLimitBand = 1e-7;

// Under a max-q limit, the flows at x of a structure's phase `kind` (its own law), of the
// boundary arc and of full flow.
struct LimitFlows {
  double own = 0, boundary = 0, full = 0;
};
LimitFlows limit_flows(const Context& ctx, GoddardPhase kind, const AscentState& x) {
  const LocalConditions c = local_conditions(ctx.problem.dynamics, x);
  const double full = ctx.full_flow(c.drag_N, c.exhaust_velocity_m_s, x[kMass]);
  const double own =
      kind == GoddardPhase::kBoost ? full : phase_flow(ctx, kind, ctx.partials(x), x);
  return {own, ctx.boundary_flow(c, x), full};
}

// What a structure's phase flies at x under a max-q limit: its own law below the limit, or on
// it where that flow would not lift q; else the boundary arc where the bound lets it hold q,
// or full flow (and q falls).
GoddardPhase law_at(const Context& ctx, GoddardPhase kind, const AscentState& x) {
  if (!ctx.limits_q() || kind == GoddardPhase::kMaxQ ||
      ctx.dynamic_pressure(x) < ctx.q_max * (1.0 - kLimitBand))
    return kind;
  const LimitFlows f = limit_flows(ctx, kind, x);
  if (f.own <= f.boundary)
    return kind;
  return f.boundary <= f.full ? GoddardPhase::kMaxQ : GoddardPhase::kBoost;
}

// How a structure's phase changes its law inside its time (fly_structure_phase): onto the
// max-q limit (kOntoLimit), off it where the bound cannot hold q (kBoundOff) or the phase's own
// law flies below it (kOwnBelow); an arc onto a Cd(Mach) kink (kKink: held where the slope of
// D rises, crossed where it falls), a hold off it onto the arc above (kAbove) or below
// (kBelow), as solve_indirect's burn_across_kinks.
enum class Switch { kOntoLimit, kBoundOff, kOwnBelow, kKink, kAbove, kBelow };
struct Trigger {
  Event event;
  Switch to;
};

Event onto_limit(const Context& ctx) {
  return [&ctx](const AscentState& y, double) {
    return ctx.q_max * (1.0 + kLimitBand) - ctx.dynamic_pressure(y);
  };
}

// The switches out of `law` for a phase of kind `kind` at x.
std::vector<Trigger> phase_triggers(const Context& ctx, GoddardPhase kind, GoddardPhase law,
                                    const AscentState& x) {
  std::vector<Trigger> out;
  if (law == GoddardPhase::kMaxQ) {
    if (ctx.bounded()) {
      out.push_back({[&ctx](const AscentState& y, double) { return ctx.boundary_headroom(y); },
                     Switch::kBoundOff});
    }
    if (kind != GoddardPhase::kMaxQ) {
      out.push_back({[&ctx, kind](const AscentState& y, double) {
                       const LimitFlows f = limit_flows(ctx, kind, y);
                       return f.own - f.boundary;
                     },
                     Switch::kOwnBelow});
    }
    return out;
  }
  if (ctx.limits_q())
    out.push_back({onto_limit(ctx), Switch::kOntoLimit});
  if (kind == GoddardPhase::kArc && law == GoddardPhase::kArc && ctx.has_kinks())
    out.push_back({kink_crossing(ctx, x), Switch::kKink});
  if (kind == GoddardPhase::kArc && law == GoddardPhase::kMachHold) {
    out.push_back({[&ctx](const AscentState& y, double) { return -ctx.kink_surface(y, 1).S; },
                   Switch::kAbove});
    out.push_back({[&ctx](const AscentState& y, double) { return ctx.kink_surface(y, -1).S; },
                   Switch::kBelow});
  }
  return out;
}

// The law after switch `to` at x (the law's stretch started at `from`); a kink's speed is set
// on the kink (a hold) or just across it (kKinkNudge).
GoddardPhase switch_law(const Context& ctx, GoddardPhase kind, Switch to, const AscentState& from,
                        AscentState& x) {
  const double v_k = ctx.has_kinks() ? ctx.nearest_kink(x[kAltitude], x[kVelocity]).v_k : 0.0;
  switch (to) {
    case Switch::kOntoLimit:
      return law_at(ctx, kind, x);  // hold it, fly on, or full flow
    case Switch::kBoundOff:
      return GoddardPhase::kBoost;
    case Switch::kOwnBelow:
      return kind;
    case Switch::kKink:
      if (ctx.forward_kink(x)) {  // held
        x[kVelocity] = v_k;
        return GoddardPhase::kMachHold;
      }
      x[kVelocity] = Context::beside_kink(v_k, x[kVelocity] > from[kVelocity]);
      return GoddardPhase::kArc;
    case Switch::kAbove:
    case Switch::kBelow:
      x[kVelocity] = Context::beside_kink(v_k, to == Switch::kAbove);
      return GoddardPhase::kArc;
  }
  return kind;
}

}  // namespace

bool below_surface(const Context& ctx, const AscentState& x) {
  return ctx.surface(x).S > kSurfaceBand * x[kMass] * ctx.problem.dynamics.gravity(x[kAltitude]);
}

Event kink_crossing(const Context& ctx, const AscentState& x) {
  std::vector<std::pair<std::size_t, double>> kinks;  // each kink and the side x is on
  for (std::size_t k = 0; k < ctx.problem.dynamics.kink_mach.size(); ++k)
    kinks.emplace_back(k, x[kVelocity] >= ctx.kink_speed(k, x[kAltitude]) ? 1.0 : -1.0);
  return [&ctx, kinks](const AscentState& y, double) {
    double f = kInf;
    for (const auto& [k, side] : kinks)
      f = std::min(f, side * (y[kVelocity] - ctx.kink_speed(k, y[kAltitude])));
    return f;
  };
}

PhaseEnd fly_structure_phase(PhaseIntegrator& f, GoddardPhase kind,
                             const std::vector<Event>& events) {
  const Context& ctx = f.ctx;
  const std::size_t own = events.size();  // the structure's events; the switches follow
  if (kind == GoddardPhase::kArc && ctx.bounded() && !ctx.has_kinks() && below_surface(ctx, f.x)) {
    std::vector<Event> to_surface = events;
    to_surface.emplace_back([&ctx](const AscentState& y, double) { return ctx.surface(y).S; });
    if (ctx.limits_q())
      to_surface.push_back(onto_limit(ctx));
    PhaseEnd e = f.full_flow(to_surface);
    if (e.event < own)
      return e;  // burnout, the phase's time, or the next phase's start before the surface
  }
  GoddardPhase law = law_at(ctx, kind, f.x);
  for (int switches = 0;; ++switches) {
    std::vector<Trigger> triggers = phase_triggers(ctx, kind, law, f.x);
    std::vector<Event> all = events;
    for (const Trigger& w : triggers)
      all.push_back(w.event);
    const AscentState start = f.x;  // where the law's stretch starts
    PhaseEnd e = law == GoddardPhase::kBoost ? f.full_flow(all) : f.fly(law, all);
    if (e.event < own)
      return e;
    if (switches > 32) {
      throw PhysicsError(fmt::format(
          "a phase of the structure switches between its law, the max-q limit and Mach holds "
          "more than 32 times before t = {} s",
          e.t));
    }
    law = switch_law(ctx, kind, triggers[e.event - own].to, start, f.x);
  }
}

}  // namespace apogee::indirect

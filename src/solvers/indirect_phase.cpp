// One phase of the indirect solver's flights (indirect_phase.hpp): the flow and the rate of each
// phase's law, and the phase integrated with its events.
#include "indirect_phase.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/models/ascent_steppers.hpp"

namespace apogee::indirect {

double phase_flow(const Context& ctx, GoddardPhase phase, const DynamicsPartials& p,
                  const AscentState& x) {
  switch (phase) {
    case GoddardPhase::kBoost:
      return ctx.u_max;
    case GoddardPhase::kArc:
      return ctx.arc_flow(p, x);
    case GoddardPhase::kMaxAcceleration:
      return ctx.acceleration_flow(p.D, p.c, x[kMass]);
    case GoddardPhase::kMaxQ:
      return std::min(ctx.boundary_flow({p.c, std::nan(""), p.D, p.g}, x),
                      ctx.full_flow(p.D, p.c, x[kMass]));
    case GoddardPhase::kMachHold:
      return std::clamp(ctx.hold_flow({p.c, std::nan(""), p.D, p.g}, x), 0.0,
                        ctx.full_flow(p.D, p.c, x[kMass]));
    default:
      return 0.0;
  }
}

AscentState phase_rate(const Context& ctx, GoddardPhase phase, const AscentState& x) {
  if (phase != GoddardPhase::kArc) {
    ++ctx.evaluations;
    const LocalConditions c = local_conditions(ctx.problem.dynamics, x);
    DynamicsPartials p;  // the values only: no phase but the arc needs partials
    p.D = c.drag_N;
    p.c = c.exhaust_velocity_m_s;
    p.g = c.gravity_m_s2;
    return ascent_rate(x, c, constant_mass_flow(phase_flow(ctx, phase, p, x), c));
  }
  const DynamicsPartials p = ctx.partials(x);
  const double u = ctx.arc_flow(p, x);
  return ascent_rate(x, {p.c, std::nan(""), p.D, p.g}, {u * p.c, u});
}

bool is_full_flow(GoddardPhase p) {
  return p == GoddardPhase::kBoost || p == GoddardPhase::kMaxAcceleration;
}

namespace {

// Appends the sample of (t, x) under the phase's law (nothing without a sample vector).
void record(const Context& ctx, std::vector<IndirectSample>* samples, GoddardPhase phase, double t,
            const AscentState& x) {
  if (samples == nullptr)
    return;
  const DynamicsPartials p = ctx.partials(x);
  const double u = phase_flow(ctx, phase, p, x);
  samples->push_back({phase, t, x[kAltitude], x[kVelocity], x[kMass], u, u * p.c, 0.0});
}

// Time in the last step where event f crosses 0 (f > 0 at the step's start).
template <class Stepper>
double locate_event(const Stepper& stepper, const Event& f) {
  AscentState x;
  auto at = [&](double t) {
    stepper.calc_state(t, x);
    return f(x, t);
  };
  const double t0 = stepper.previous_time(), t1 = stepper.current_time();
  const double f0 = at(t0), f1 = at(t1);
  if (f1 == 0.0 || f0 <= 0.0 || f1 > 0.0)
    return f0 <= 0.0 ? t0 : t1;
  return solve_bracketed(at, t0, t1, f0, f1).root();
}

}  // namespace

PhaseEnd run_phase(const Context& ctx, GoddardPhase phase, const AscentState& x0, double t0,
                   double dt0, const std::vector<Event>& events,
                   std::vector<IndirectSample>* samples) {
  // A trial stage that has left the finite states stops the phase here, before the models see
  // it (the atmosphere would report a NaN altitude as out of its range).
  auto rhs = [&](const AscentState& x, AscentState& dxdt, double t) {
    if (!x.allFinite()) {
      throw PhysicsError(
          fmt::format("the {} phase of the optimal program failed at t = {} s (non-finite state)",
                      to_string(phase), t));
    }
    dxdt = phase_rate(ctx, phase, x);
  };
  const double max_dt =
      phase == GoddardPhase::kCoast
          ? coast_max_step(x0[kVelocity], ctx.problem.dynamics.gravity(x0[kAltitude]))
          : 0.0;
  auto stepper = make_ascent_dense_output(ctx.settings.atol, ctx.settings.rtol, max_dt);
  stepper.initialize(x0, t0, dt0);
  record(ctx, samples, phase, t0, x0);
  std::vector<bool> armed;
  armed.reserve(events.size());
  for (const Event& e : events)
    armed.push_back(e(x0, t0) > 0.0);
  for (int steps = 1;; ++steps) {
    stepper.do_step(rhs);
    const AscentState& x = stepper.current_state();
    if (!x.allFinite() || steps > ctx.settings.max_steps) {
      throw PhysicsError(fmt::format("the {} phase of the optimal program failed at t = {} s ({})",
                                     to_string(phase), stepper.current_time(),
                                     x.allFinite() ? "too many steps" : "non-finite state"));
    }
    // The earliest armed event that fired in this step ends the phase.
    PhaseEnd end{x, kInf, events.size()};
    for (std::size_t i = 0; i < events.size(); ++i) {
      const double f = events[i](x, stepper.current_time());
      if (armed[i] && f <= 0.0) {
        const double t = locate_event(stepper, events[i]);
        if (t < end.t)
          end = {x, t, i};
      }
      armed[i] = armed[i] || f > 0.0;
    }
    if (end.event < events.size()) {
      stepper.calc_state(end.t, end.x);
      record(ctx, samples, phase, end.t, end.x);
      return end;
    }
    if (phase != GoddardPhase::kCoast && x[kVelocity] < 0.0) {
      throw PhysicsError(fmt::format(
          "the rocket falls back during the {} phase of the optimal program at t = {} s",
          to_string(phase), stepper.current_time()));
    }
    record(ctx, samples, phase, stepper.current_time(), x);
  }
}

}  // namespace apogee::indirect

// A flight of the indirect solver built phase by phase (phase_integrator.hpp): each phase flown
// from where the last one ended, full flow across the switches between the bound and the
// acceleration limit, impulses, and the coast with the flight's summary.
#include "phase_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "apogee/core/error.hpp"

namespace apogee::indirect {
namespace {

// The name of a program's structure: its phases' names joined with "_" (kBoost "full_thrust").
std::string structure_name(const std::vector<IndirectPhase>& phases) {
  std::string s;
  for (const IndirectPhase& ph : phases) {
    if (!s.empty())
      s += '_';
    s += ph.kind == GoddardPhase::kBoost ? "full_thrust" : to_string(ph.kind);
  }
  return s;
}

// Thrust and mass flow of the arc's feedback law at x.
std::pair<double, double> arc_flow_and_thrust(const Context& ctx, const AscentState& x) {
  const DynamicsPartials p = ctx.partials(x);
  const double u = ctx.arc_flow(p, x);
  return {u, u * p.c};
}

bool is_arc(const IndirectPhase& p) {
  return p.kind == GoddardPhase::kArc;
}

}  // namespace

PhaseEnd PhaseIntegrator::fly(GoddardPhase phase, const std::vector<Event>& events) {
  PhaseEnd e = run_phase(ctx, phase, x, t, ctx.first_step(), events, samples);
  result.phases.push_back({phase, t, e.t, x, e.x});
  x = e.x;
  t = e.t;
  return e;
}

PhaseEnd PhaseIntegrator::full_flow(const std::vector<Event>& events) {
  const Context& context = ctx;
  const auto excess = [&context](const AscentState& y) {  // u_a - u_max: > 0 where the bound binds
    const LocalConditions c = local_conditions(context.problem.dynamics, y);
    return context.acceleration_flow(c.drag_N, c.exhaust_velocity_m_s, y[kMass]) - context.u_max;
  };
  const bool both = std::isfinite(ctx.u_max) && std::isfinite(ctx.a_max);
  GoddardPhase kind = ctx.full_phase(x);
  for (int switches = 0;; ++switches) {
    std::vector<Event> all = events;
    if (both) {
      const double sign = kind == GoddardPhase::kBoost ? 1.0 : -1.0;
      all.emplace_back([excess, sign](const AscentState& y, double) { return sign * excess(y); });
    }
    PhaseEnd e = fly(kind, all);
    if (e.event < events.size())
      return e;
    if (switches > 16) {
      throw PhysicsError(fmt::format(
          "full thrust switches between the bound and the acceleration limit more than 16 times "
          "before t = {} s",
          t));
    }
    kind = kind == GoddardPhase::kBoost ? GoddardPhase::kMaxAcceleration : GoddardPhase::kBoost;
  }
}

void PhaseIntegrator::impulse(const AscentState& to) {
  result.phases.push_back({GoddardPhase::kImpulse, t, t, x, to});
  if (samples) {
    samples->push_back({GoddardPhase::kImpulse, t, x[kAltitude], x[kVelocity], x[kMass], 0.0, 0.0,
                        x[kMass] - to[kMass]});
  }
  x = to;
}

void PhaseIntegrator::merge_phases() {
  std::vector<IndirectPhase> out;
  for (const IndirectPhase& p : result.phases) {
    if (!out.empty() && out.back().kind == p.kind) {
      out.back().t_end = p.t_end;
      out.back().x_end = p.x_end;
    } else {
      out.push_back(p);
    }
  }
  result.phases = std::move(out);
}

void PhaseIntegrator::finish() {
  const DirectProblem& problem = ctx.problem;
  IndirectResult& r = result;
  const Event apogee = [](const AscentState& y, double) { return y[kVelocity]; };
  r.boost_end = r.phases.front().x_end;
  r.boost_end_time = r.phases.front().t_end;
  const auto first_arc = std::find_if(r.phases.begin(), r.phases.end(), is_arc);
  r.has_arc = first_arc != r.phases.end();
  if (r.has_arc) {
    std::tie(r.arc_mass_flow_start, r.arc_thrust_start) =
        arc_flow_and_thrust(ctx, first_arc->x_start);
    const auto last_arc = std::find_if(r.phases.rbegin(), r.phases.rend(), is_arc);
    std::tie(r.arc_mass_flow_end, r.arc_thrust_end) = arc_flow_and_thrust(ctx, last_arc->x_end);
  }
  x[kMass] = problem.m_r;
  const double t_burnout = t;
  r.flight.burn_time_s = t;
  r.flight.burnout_velocity_m_s = x[kVelocity];
  r.flight.burnout_altitude_m = x[kAltitude];
  r.flight.propellant_kg = problem.m_o - problem.m_r;
  const PhaseEnd top = fly(GoddardPhase::kCoast, {apogee});
  r.flight.coast_time_s = top.t - t_burnout;
  r.flight.apogee_m = top.x[kAltitude];
  if (samples)
    samples->back().v = 0.0;  // the event: v(t_a) = 0
  r.structure = structure_name(r.phases);
}

}  // namespace apogee::indirect

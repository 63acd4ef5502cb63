// A program of given structure flown (fly_structure, indirect_optimal.hpp): the phases a
// structure may name, the events that end each phase (its time, burnout, the next phase's start),
// its impulses, and the flight of its phases in turn to burnout and the coast.
#include "apogee/solvers/indirect_optimal.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "indirect_context.hpp"
#include "phase_integrator.hpp"
#include "structure_phase.hpp"

namespace apogee {
namespace {

using indirect::below_surface;
using indirect::Context;
using indirect::Event;
using indirect::kink_crossing;
using indirect::PhaseIntegrator;

// Where a structure's phase `from` ends early because the state reached the start of the next
// phase `to` (x: the state at the phase's start): the first Cd(Mach) kink its speed crosses
// (before a Mach hold), the surface of either side of the kink (a hold before the arc), the
// singular surface (full flow or a boundary arc before the arc, without kinks). Entering the
// next phase sooner would start it off its manifold, and the apogee would peak in a corner at
// the crossing; later, its time is the same flight (the apogee is flat in it).
std::optional<Event> entry_event(const Context& ctx, GoddardPhase from, GoddardPhase to,
                                 const AscentState& x) {
  if (to == GoddardPhase::kArc && from == GoddardPhase::kMachHold) {
    return [&ctx](const AscentState& y, double) {
      return std::min(-ctx.kink_surface(y, 1).S, ctx.kink_surface(y, -1).S);
    };
  }
  if (to == GoddardPhase::kMachHold && from != GoddardPhase::kImpulse)
    return kink_crossing(ctx, x);
  if (to == GoddardPhase::kArc && from != GoddardPhase::kImpulse) {
    // Not from full flow that leaves an arc (on S = 0), nor across Cd(Mach) kinks, where S
    // jumps: it would fire on a kink, where a hold, not the arc, follows.
    if (ctx.has_kinks() || !below_surface(ctx, x))
      return std::nullopt;
    return [&ctx](const AscentState& y, double) { return ctx.surface(y).S; };
  }
  return std::nullopt;
}

// The phases a structure may name, and the problems they need.
void check_structure(const Context& ctx, const ProgramStructure& s) {
  if (s.phases.empty() || s.parameters.size() + 1 != s.phases.size())
    throw std::invalid_argument("fly_structure: one parameter for each phase but the last");
  for (std::size_t i = 0; i < s.phases.size(); ++i) {
    const GoddardPhase kind = s.phases[i];
    const bool known = kind == GoddardPhase::kImpulse || kind == GoddardPhase::kBoost ||
                       kind == GoddardPhase::kArc || kind == GoddardPhase::kMaxQ ||
                       kind == GoddardPhase::kMachHold;
    if (!known || (kind == GoddardPhase::kImpulse && ctx.bounded()) ||
        (kind == GoddardPhase::kBoost && !ctx.bounded()) ||
        (kind == GoddardPhase::kMaxQ && !ctx.limits_q()) ||
        (kind == GoddardPhase::kMachHold && !ctx.has_kinks())) {
      throw std::invalid_argument(
          fmt::format("fly_structure: phase {} ({}) does not fit the problem", i, to_string(kind)));
    }
    if (i < s.parameters.size() && !(s.parameters[i] >= 0.0 && std::isfinite(s.parameters[i])))
      throw std::invalid_argument(fmt::format("fly_structure: parameter {} must be >= 0", i));
  }
}

// An impulse of a structure at f's (t, x): the speed grows by dv at constant h (the launch
// impulse at t = 0 from rest, a jump across a Cd(Mach) kink later), burning m (1 - exp(-dv /
// c(h))); at most the propellant left, and under a max-q limit at most onto the limit speed.
void structure_impulse(PhaseIntegrator& f, double dv) {
  const Context& ctx = f.ctx;
  const DirectProblem& problem = ctx.problem;
  const AscentState from = f.x;
  const double h = from[kAltitude];
  const double c = problem.dynamics.exhaust_velocity(h);
  dv = std::min(dv, c * std::log(from[kMass] / problem.m_r));
  if (ctx.limits_q())
    dv = std::min(dv, std::max(0.0, std::sqrt(2.0 * ctx.q_max / problem.dynamics.density(h)) -
                                        from[kVelocity]));
  f.impulse(
      AscentState(h, from[kVelocity] + dv, std::max(problem.m_r, from[kMass] * std::exp(-dv / c))));
  if (f.t == 0.0)
    f.result.impulse_mass = problem.m_o - f.x[kMass];
}

// The events that end phase i of a structure started at (t, x): burnout (0), then, unless it
// is the last phase, its time (1) and the next flown phase's start (entry_event).
std::vector<Event> structure_events(const Context& ctx, const ProgramStructure& s, std::size_t i,
                                    double t, const AscentState& x) {
  std::vector<Event> events;
  events.emplace_back(
      [m_r = ctx.problem.m_r](const AscentState& y, double) { return y[kMass] - m_r; });
  if (i + 1 < s.phases.size()) {
    events.emplace_back(
        [t_end = t + s.parameters[i]](const AscentState&, double tt) { return t_end - tt; });
    std::size_t next = i + 1;  // the next phase that is flown (of some time, or the last)
    while (next + 1 < s.phases.size() && s.parameters[next] == 0.0)
      ++next;
    if (std::optional<Event> e = entry_event(ctx, s.phases[i], s.phases[next], x))
      events.push_back(std::move(*e));
  }
  return events;
}

}  // namespace

IndirectResult fly_structure(const DirectProblem& problem, const IndirectSettings& settings,
                             const ProgramStructure& structure,
                             std::vector<IndirectSample>* samples) {
  check_problem(problem);
  const Context ctx(problem, settings);
  check_structure(ctx, structure);
  PhaseIntegrator f(ctx, AscentState(problem.h_o, 0.0, problem.m_o), 0.0, samples);
  for (std::size_t i = 0; i < structure.phases.size(); ++i) {
    const GoddardPhase kind = structure.phases[i];
    const bool last = i + 1 == structure.phases.size();
    if (!last && structure.parameters[i] == 0.0)
      continue;  // a phase of no time, or an impulse of no speed
    if (kind == GoddardPhase::kImpulse) {
      structure_impulse(f, last ? indirect::kInf : structure.parameters[i]);
      if (f.x[kMass] <= problem.m_r)
        break;
      continue;
    }
    const indirect::PhaseEnd e =
        indirect::fly_structure_phase(f, kind, structure_events(ctx, structure, i, f.t, f.x));
    if (e.event == 0)
      break;  // burnout: the later phases are not flown
  }
  if (f.x[kMass] > problem.m_r * (1.0 + 1e-12))
    throw PhysicsError("fly_structure: the structure's last phase ends before burnout");
  f.merge_phases();
  f.finish();
  IndirectResult r = std::move(f.result);
  r.rhs_evaluations = ctx.evaluations;
  return r;
}

}  // namespace apogee

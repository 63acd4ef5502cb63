#pragma once
// One phase of the indirect solver's flights, integrated with events (internal): the mass flow
// each phase's law flies, and the integration of a phase by Boost.Odeint's controlled
// Dormand-Prince 5(4) with dense output until the first of its events fires, located on the
// interpolant by TOMS 748.

#include <cstddef>
#include <functional>
#include <vector>

#include "indirect_context.hpp"

namespace apogee::indirect {

// The mass flow of a phase at a state (kBoost: the bound; kArc: the singular arc's feedback;
// kMaxAcceleration, kMaxQ, kMachHold: the flows that hold their limit or kink; else 0).
double phase_flow(const Context& ctx, GoddardPhase phase, const DynamicsPartials& p,
                  const AscentState& x);

// d/dt of the state under the phase's law.
AscentState phase_rate(const Context& ctx, GoddardPhase phase, const AscentState& x);

// A phase at the largest flow allowed (the bound or the acceleration limit).
bool is_full_flow(GoddardPhase p);

// An event of a phase: the phase ends where f(state) falls to 0 or below.
using Event = std::function<double(const AscentState&, double)>;

// The end of one phase: the state, its time, and which event ended it.
struct PhaseEnd {
  AscentState x;
  double t = 0;
  std::size_t event = 0;
};

// Integrates a phase from (t0, x0) until one of the events fires; every accepted step is
// recorded in `samples` (if not null). An event that is not positive at the start (a switch just
// taken) is armed only once it has been positive. `dt0` is the first trial step.
// @throw PhysicsError where the state leaves the finite states, the steps exceed max_steps, or
// the rocket falls back before the coast.
PhaseEnd run_phase(const Context& ctx, GoddardPhase phase, const AscentState& x0, double t0,
                   double dt0, const std::vector<Event>& events,
                   std::vector<IndirectSample>* samples);

}  // namespace apogee::indirect

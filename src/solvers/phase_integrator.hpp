#pragma once
// A flight of the indirect solver built phase by phase (internal): what every phase of
// solve_indirect and fly_structure shares (the problem with its scales, Context; the result
// being built, its phases; the state and time where the next phase starts; the sink of the
// accepted steps), and the phases it flies from there: a phase under its law until an event,
// full flow (the bound or the acceleration limit, whichever is tighter), an impulse, and the
// coast that ends the flight.

#include <vector>

#include "indirect_context.hpp"
#include "indirect_phase.hpp"

namespace apogee::indirect {

struct PhaseIntegrator {
  const Context& ctx;
  IndirectResult result;  // the phases flown so far; the summary once finished
  AscentState x;          // where the next phase starts
  double t = 0;
  std::vector<IndirectSample>* samples = nullptr;  // every accepted step, if not null

  PhaseIntegrator(const Context& context, const AscentState& x0, double t0,
                  std::vector<IndirectSample>* sink)
      : ctx(context), x(x0), t(t0), samples(sink) {}

  // Flies `phase` from (t, x) until one of `events` fires (run_phase), appends it to the phases
  // and moves (t, x) to its end.
  PhaseEnd fly(GoddardPhase phase, const std::vector<Event>& events);
  // Full flow, the largest the bound and the acceleration limit allow, from (t, x) until one of
  // `events` fires: phases kBoost (on the bound) and kMaxAcceleration (on the limit, thrust
  // m a_max + D), switching where the tighter one changes. The end, with the index of the event
  // that fired.
  PhaseEnd full_flow(const std::vector<Event>& events);
  // An impulse at t from x to `to` (at constant h): the phase, and its sample with the mass
  // burnt.
  void impulse(const AscentState& to);
  // Joins consecutive phases of one kind (a boost continued past a zero-length arc).
  void merge_phases();
  // The burn's summary from its phases (boost end, arc flows) and the coast from burnout (x at
  // t, its mass set to m_r) to the apogee: the program's flight and its structure's name.
  void finish();
};

}  // namespace apogee::indirect

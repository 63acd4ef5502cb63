#pragma once
// One phase of a program of given structure (internal; fly_structure, indirect_optimal.hpp):
// its own law (full flow, the singular arc, the boundary arc, a Mach hold) from wherever the
// state is, and the laws it switches to inside its time: onto the max-q limit and off it, an arc
// onto a Cd(Mach) kink (held or crossed) and a hold off it, as solve_indirect's phases do.

#include <vector>

#include "indirect_context.hpp"
#include "indirect_phase.hpp"
#include "phase_integrator.hpp"

namespace apogee::indirect {

// True where x lies below the singular surface by more than kSurfaceBand m g (full flow wanted).
bool below_surface(const Context& ctx, const AscentState& x);

// The event of the first Cd(Mach) kink the speed crosses from x, on whichever side of each x is.
Event kink_crossing(const Context& ctx, const AscentState& x);

// Flies one phase of a structure from f's (t, x) until one of `events` fires (structure_events):
// an arc that starts below the surface reaches it at full flow first (its law would approach
// it over the relaxation time instead; not across kinks, as in entry_event). Under a max-q
// limit, full flow, the arc or a hold that reaches it holds it (the boundary arc) for the rest
// of the phase's time, and where holding q needs more than the bound, full flow follows until q
// is on the limit again (as the boost of solve_indirect): every structure flies within the
// limit. The end, with the index of the structure's event that fired.
PhaseEnd fly_structure_phase(PhaseIntegrator& f, GoddardPhase kind,
                             const std::vector<Event>& events);

}  // namespace apogee::indirect

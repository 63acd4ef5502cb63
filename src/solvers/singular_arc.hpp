#pragma once
// The singular arc of the indirect solver's burn (internal; docs/theory/goddard.md, "General
// models: the singular surface"): from the surface to burnout, across the kinks of a Cd(Mach) table
// where it holds or jumps them (kink_arcs.hpp), or under a bound cut short where its flow would
// exceed it, at the exit where the switching function returns to 0 at burnout, full flow
// following to burnout.

#include "phase_integrator.hpp"

namespace apogee::indirect {

// The burn from the surface (f at the boost's end or the impulse's) to burnout; `kink` >= 0:
// held on that Cd(Mach) kink from the start. Sets the result's arc exit where the bound cuts
// the arc short.
void burn_along_surface(PhaseIntegrator& f, int kink);

}  // namespace apogee::indirect

#pragma once
// The singular arc across the kinks of a Cd(Mach) table (internal; docs/theory/goddard.md,
// "Cd(Mach) tables"): the Mach number held on a forward kink, the jump across a backward one (Eq.
// G7).

#include "phase_integrator.hpp"

namespace apogee::indirect {

// The unbounded burn from the surface or a kink (`kink` >= 0: held from the start) to burnout
// across the kinks of Cd(Mach): the arc until its speed reaches a kink. On a forward kink (S
// above it < S below it: the slope of D in v jumps up) the Mach number is held (kMachHold) until
// the surface of one side reaches the kink (S above = 0: the arc above it; S below = 0: the arc
// below), then the arc again. Below a backward kink the arc jumps onto the surface above it
// where Eq. G7 holds; an arc that reaches a backward kink without jumping crosses it on the arc,
// and the checks say what fails.
void burn_across_kinks(PhaseIntegrator& f, int kink);

}  // namespace apogee::indirect

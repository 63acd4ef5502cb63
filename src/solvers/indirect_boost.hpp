#pragma once
// The start of the indirect solver's burn (internal; docs/theory/goddard.md, "General models: the
// singular surface", and docs/theory/limits.md §3): the impulse at t = 0 onto the singular surface
// (unbounded flow: each end of it an extremal's start) or full flow at launch (bounded), and
// under a max-q limit the boundary arcs q = q_max they meet before the surface.

#include <vector>

#include "indirect_context.hpp"
#include "phase_integrator.hpp"

namespace apogee::indirect {

// Where the impulse at t = 0 ends: at v_0 = c ln(m_o / m_1) on the surface, on a Cd(Mach) kink
// to hold it (`kink` >= 0), or with the whole propellant burnt (pure impulse, no surface).
struct ImpulseEnd {
  double v0 = 0;
  bool reaches_surface = true;
  int kink = -1;
};

// The ends of the impulse: where G(v_0) = S(h_o, v_0, m_o exp(-v_0 / c)) changes sign from + to
// -. Without kinks the one root on [0, c ln(m_o / m_r)], or the pure impulse where G stays >= 0.
// With kinks G jumps at each of them, and every change of sign is an extremal's start: a root
// between two kinks, or a kink where G jumps from >= 0 to < 0 (docs/theory/goddard.md, "Cd(Mach)
// tables"); the pure impulse where G ends >= 0.
std::vector<ImpulseEnd> impulse_ends(const Context& ctx);

// The burn's start from launch (f at (h_o, 0, m_o), t = 0): the impulse to `end` (unbounded
// flow) or full flow, and under a max-q limit the boundary arcs q = q_max it meets: full flow
// until the singular surface (S = 0), burnout or the limit; the boundary arc until the surface,
// burnout or where holding q needs more than the bound (full flow again, q then falls below the
// limit). True when the singular arc follows, false at burnout.
bool fly_boost(PhaseIntegrator& f, const ImpulseEnd& end);

}  // namespace apogee::indirect

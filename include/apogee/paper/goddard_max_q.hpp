#pragma once
// The optimal program of the paper's model under a dynamic-pressure limit q <= q_max (constant
// air of density rho, thrust unbounded), in closed form (docs/theory/limits.md §3): an impulse onto
// the limit speed v_l = sqrt(2 q_max / rho), the boundary arc at v = v_l with thrust K v_l^2 + m g,
// the singular arc from where the surface m g = K v^2 (1 + v / v_j) passes v_l, the coast.

#include <optional>
#include <vector>

#include "apogee/paper/goddard.hpp"
#include "apogee/paper/optimum.hpp"

namespace apogee {

struct GoddardMaxQ {
  double q_max_Pa = 0;
  double v_limit_m_s = 0;       //!< v_l
  double impulse_mass = 0;      //!< m_o - m_1, m_1 = m_o exp(-v_l / v_j)
  double boundary_start_m = 0;  //!< m_1
  //! End of the boundary arc: the junction with the singular arc, or burnout.
  double boundary_end_t = 0, boundary_end_h = 0, boundary_end_m = 0;
  bool has_arc = false;  //!< the singular arc follows (else the boundary arc lasts to burnout)
  BurnoutState burnout{};
  Trajectory trajectory;  //!< burn + coast (Eqs. 14-16)
};

//! The constrained optimum, or empty when the limit does not bind: the unconstrained impulse
//! reaches at most v_l (1/2 rho v_1^2 <= q_max), so solve_goddard's program keeps within it.
//! @throw PhysicsError as solve_goddard; std::invalid_argument unless rho > 0 and q_max > 0.
std::optional<GoddardMaxQ> solve_goddard_max_q(const PaperModel& model, double rho_kg_m3,
                                               double q_max_Pa);

//! The program as samples: the impulse (two samples at t = 0), `points` samples of the boundary
//! arc (phase kMaxQ) and of the singular arc, and `coast_points` of the coast to the apogee.
std::vector<GoddardSample> sample_goddard_max_q(const PaperModel& model, const GoddardMaxQ& r,
                                                int points, int coast_points);

}  // namespace apogee

#pragma once
// The ideal nozzle: a rocket engine's chamber state and the jet velocity of its isentropic,
// fully expanded flow (paper section 3.3).

namespace apogee {

//! Chamber state of a rocket engine, SI units.
struct ChamberState {
  double temperature_K;       //!< stagnation temperature T_c (K)
  double pressure_Pa;         //!< stagnation pressure p_c (Pa)
  double gamma;               //!< ratio of specific heats of the jet gas (-)
  double gas_constant_J_kgK;  //!< specific gas constant of the jet gas (J/(kg K))
};

//! Exhaust speed (m/s) of a calorically perfect gas expanded isentropically from the chamber
//! state to the exit pressure `exit_pressure_Pa` (ideal, fully expanded nozzle; paper section 3.3):
//! \f[ v_j = \sqrt{\frac{2\gamma}{\gamma-1} R T_c \left[1 - (p_e/p_c)^{(\gamma-1)/\gamma}\right]}
//! \f]
//! @throw std::invalid_argument unless T_c > 0, gamma > 1, R > 0 and 0 <= p_e < p_c.
double ideal_jet_velocity(const ChamberState& chamber, double exit_pressure_Pa);

}  // namespace apogee

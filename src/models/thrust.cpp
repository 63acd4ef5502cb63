// Thrust per unit mass flow (thrust.hpp): the constant jet and the nozzle of fixed design exit
// pressure, whose thrust gains a pressure term as the ambient pressure falls.

#include "apogee/models/thrust.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace apogee {

std::string ConstantJet::description() const {
  return fmt::format("constant jet velocity (the paper): {} m/s", v_j_);
}

NozzleExit nozzle_exit(const ChamberState& c, double exit_pressure_Pa) {
  if (!(exit_pressure_Pa > 0.0)) {
    throw std::invalid_argument("nozzle_exit: the exit pressure must be > 0");
  }
  NozzleExit e{};
  e.pressure_Pa = exit_pressure_Pa;
  e.velocity_m_s = ideal_jet_velocity(c, exit_pressure_Pa);
  // Isentropic expansion: T_e = T_c (p_e / p_c)^((gamma - 1) / gamma).
  e.temperature_K =
      c.temperature_K * std::pow(exit_pressure_Pa / c.pressure_Pa, (c.gamma - 1.0) / c.gamma);
  e.density_kg_m3 = exit_pressure_Pa / (c.gas_constant_J_kgK * e.temperature_K);
  return e;
}

DesignExitNozzle::DesignExitNozzle(const ChamberState& chamber, double exit_pressure_Pa)
    : exit_(nozzle_exit(chamber, exit_pressure_Pa)) {}

double DesignExitNozzle::exhaust_velocity(double ambient_Pa) const {
  // c = v_e + (p_e - p_a) / (rho_e v_e)
  return exit_.velocity_m_s +
         (exit_.pressure_Pa - ambient_Pa) / (exit_.density_kg_m3 * exit_.velocity_m_s);
}

std::string DesignExitNozzle::description() const {
  return fmt::format(
      "nozzle of design exit pressure {} Pa: v_e {} m/s, rho_e {} kg/m^3, thrust per unit mass "
      "flow v_e + (p_e - p_a) / (rho_e v_e)",
      exit_.pressure_Pa, exit_.velocity_m_s, exit_.density_kg_m3);
}

}  // namespace apogee

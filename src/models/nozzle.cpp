// The ideal nozzle's jet velocity (nozzle.hpp), with the checks of the chamber state.

#include "apogee/models/nozzle.hpp"

#include <cmath>
#include <stdexcept>

namespace apogee {

double ideal_jet_velocity(const ChamberState& c, double exit_pressure_Pa) {
  if (!(c.temperature_K > 0.0 && c.gamma > 1.0 && c.gas_constant_J_kgK > 0.0 &&
        exit_pressure_Pa >= 0.0 && exit_pressure_Pa < c.pressure_Pa)) {
    throw std::invalid_argument(
        "ideal_jet_velocity: needs T_c > 0, gamma > 1, R > 0, 0 <= p_e < p_c");
  }
  const double exponent = (c.gamma - 1.0) / c.gamma;
  // 1 - (p_e/p_c)^((g-1)/g), written with expm1 so that p_e -> p_c keeps its digits.
  const double expansion = -std::expm1(exponent * std::log(exit_pressure_Pa / c.pressure_Pa));
  return std::sqrt(2.0 * c.gamma / (c.gamma - 1.0) * c.gas_constant_J_kgK * c.temperature_K *
                   expansion);
}

}  // namespace apogee

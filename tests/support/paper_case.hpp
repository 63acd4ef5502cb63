#pragma once
// Test helper: the paper's case (section 3.3) built directly from the library's formulas.
#include "apogee/core/units.hpp"
#include "apogee/models/atmosphere.hpp"
#include "apogee/models/nozzle.hpp"
#include "apogee/models/paper_model.hpp"

namespace apogee::testing_support {

//! m_r 200 kg, the given mass ratio, T_c 2500 K and p_c 100 atm expanded to 1 atm (gamma 1.4,
//! R 287.05), air at 300 K and 1 atm, d 0.3 m, Cd 0.9, g 9.80665 m/s^2.
inline PaperModel paper_model(double mass_ratio) {
  const double v_j = ideal_jet_velocity({2500.0, 100.0 * units::kPascalPerAtmosphere, 1.4, 287.05},
                                        units::kPascalPerAtmosphere);
  const double rho = ideal_gas_density(units::kPascalPerAtmosphere, 300.0, 287.05);
  return {mass_ratio * 200.0, 200.0, v_j, drag_constant(0.9, rho, 0.3), units::kStandardGravity};
}

}  // namespace apogee::testing_support

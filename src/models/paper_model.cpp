// The paper's flight model (paper_model.hpp): its ideal delta-v, the cross-section and the drag
// constant K = Cd rho S / 2.

#include "apogee/models/paper_model.hpp"

#include <cmath>

#include "apogee/core/units.hpp"

namespace apogee {

double PaperModel::ideal_delta_v() const {
  return v_j * std::log(m_o / m_r);
}

double cross_section_area(double diameter_m) {
  return 0.25 * units::kPi * diameter_m * diameter_m;
}

double drag_constant(double drag_coefficient, double density_kg_m3, double diameter_m) {
  return 0.5 * drag_coefficient * density_kg_m3 * cross_section_area(diameter_m);  // Eq. 1b
}

}  // namespace apogee

// Notes on unusual but valid values of a spec (include/apogee/case/plausibility.hpp).

#include "apogee/case/plausibility.hpp"

#include <algorithm>
#include <numbers>

#include <fmt/format.h>

namespace apogee {

std::vector<std::string> plausibility_notes(const std::vector<double>& diameters_m,
                                            const std::vector<double>& dry_masses_kg) {
  std::vector<std::string> notes;
  if (diameters_m.empty())
    return notes;
  const double widest_m = *std::max_element(diameters_m.begin(), diameters_m.end());
  if (widest_m > kUnusualDiameter_m) {
    notes.push_back(fmt::format(
        "vehicle.diameter_m is {:.6g} m: unusual for a sounding rocket (the largest are about "
        "1 m across); if millimetres were meant, give {:.6g}",
        widest_m, widest_m / 1000.0));
  }
  if (dry_masses_kg.empty())
    return notes;
  const double narrowest_m = *std::min_element(diameters_m.begin(), diameters_m.end());
  const double heaviest_kg = *std::max_element(dry_masses_kg.begin(), dry_masses_kg.end());
  const double length_m = kUnusualSteelLength_diameters * narrowest_m;
  const double steel_kg =
      kSteelDensity_kg_m3 * std::numbers::pi / 4.0 * narrowest_m * narrowest_m * length_m;
  if (heaviest_kg > steel_kg) {
    notes.push_back(fmt::format(
        "vehicle.dry_mass_kg {:.6g} kg is heavier than a solid steel cylinder of the rocket's "
        "{:.6g} m diameter and {:.3g} m long ({:.3g} kg): check the units of the mass and the "
        "diameter",
        heaviest_kg, narrowest_m, length_m, steel_kg));
  }
  return notes;
}

}  // namespace apogee

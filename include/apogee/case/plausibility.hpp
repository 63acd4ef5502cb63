#pragma once
// Values a valid spec may hold but a sounding rocket hardly has: each gets a note that says why
// it is unusual and what it may mean (a unit slip), and the run goes on (docs/reference/spec.md,
// notes).

#include <string>
#include <vector>

namespace apogee {

//! The diameter above which a note asks whether millimetres were meant, m: the largest sounding
//! rockets are about 1 m across.
inline constexpr double kUnusualDiameter_m = 3.0;
//! A dry mass above that of a solid steel cylinder of the rocket's diameter and this many
//! diameters long gets a note (a rocket is a thin shell around its propellant).
inline constexpr double kUnusualSteelLength_diameters = 20.0;
//! Density of steel for that comparison, kg/m^3.
inline constexpr double kSteelDensity_kg_m3 = 7850.0;

//! The notes on the diameters and dry masses a spec's cases take (every value of each leaf;
//! a dry mass is compared with the smallest diameter). Empty lists are not checked.
std::vector<std::string> plausibility_notes(const std::vector<double>& diameters_m,
                                            const std::vector<double>& dry_masses_kg);

}  // namespace apogee

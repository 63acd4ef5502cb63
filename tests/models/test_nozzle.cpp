// The ideal nozzle (section 3.3, models/nozzle.hpp): the jet velocity against the hand-worked
// value of docs/theory/derivation.md §2, the vacuum limit and the limit at the chamber pressure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "apogee/core/units.hpp"
#include "apogee/models/nozzle.hpp"

namespace apogee {
namespace {

constexpr double kAtm = units::kPascalPerAtmosphere;

ChamberState paper_chamber() {
  return {2500.0, 100.0 * kAtm, 1.4, 287.05};
}

TEST(Nozzle, JetVelocityMatchesDerivation) {
  // docs/theory/derivation.md §2: |v_j| = 1917.226 m/s, printed to 7 significant digits: half a
  // unit of the last digit is 5e-4 m/s.
  EXPECT_NEAR(ideal_jet_velocity(paper_chamber(), 1.0 * kAtm), 1917.226, 5e-4);
  // Hand evaluation of the formula, 2 gamma/(gamma-1) = 7, (gamma-1)/gamma = 2/7: only rounding
  // (a few ulp of ~1.9e3) separates the two.
  const double hand = std::sqrt(7.0 * 287.05 * 2500.0 * (1.0 - std::pow(0.01, 2.0 / 7.0)));
  EXPECT_NEAR(ideal_jet_velocity(paper_chamber(), 1.0 * kAtm), hand, 1e-10);
}

TEST(Nozzle, VacuumExpansionIsTheUpperLimit) {
  // p_e = 0: v_j = sqrt(2 gamma R T_c / (gamma - 1)), rounding only.
  const double vmax = std::sqrt(7.0 * 287.05 * 2500.0);
  EXPECT_NEAR(ideal_jet_velocity(paper_chamber(), 0.0), vmax, 1e-9);
  EXPECT_LT(ideal_jet_velocity(paper_chamber(), 1.0 * kAtm), vmax);
}

TEST(Nozzle, JetVelocityVanishesAsExitPressureApproachesChamber) {
  // For p_e = p_c (1 - e), 1 - (1 - e)^a = a e (1 + (1 - a) e / 2 + ...), a = (gamma-1)/gamma,
  // so v_j -> sqrt(2 R T_c e). With e ~ 1e-8 the truncation is (1 - a) e / 4 ~ 2e-9 relative and
  // the rounding of p_e / p_c (1e-16 of a log of size 1e-8) is ~1e-8 relative: tolerance 1e-6.
  const ChamberState c = paper_chamber();
  double previous = ideal_jet_velocity(c, 0.5 * c.pressure_Pa);
  for (double e : {1e-2, 1e-4, 1e-6, 1e-8}) {
    const double p_e = c.pressure_Pa * (1.0 - e);
    const double e_exact = (c.pressure_Pa - p_e) / c.pressure_Pa;  // Sterbenz: exact
    const double v = ideal_jet_velocity(c, p_e);
    const double limit = std::sqrt(2.0 * c.gas_constant_J_kgK * c.temperature_K * e_exact);
    const double a = (c.gamma - 1.0) / c.gamma;
    EXPECT_NEAR(v / limit, 1.0, std::max(1e-6, (1.0 - a) * e)) << "e = " << e;
    EXPECT_LT(v, previous);  // monotone decreasing towards p_c
    previous = v;
  }
  EXPECT_LT(ideal_jet_velocity(c, c.pressure_Pa * (1.0 - 1e-12)), 0.2);
  EXPECT_THROW(ideal_jet_velocity(c, c.pressure_Pa), std::invalid_argument);
  EXPECT_THROW(ideal_jet_velocity(c, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace apogee

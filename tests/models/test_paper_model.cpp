// The paper's drag constant (Eq. 1b, models/paper_model.hpp) and the air density it uses
// (models/atmosphere.hpp) against the hand-worked values of docs/theory/derivation.md §1.
#include <gtest/gtest.h>

#include "apogee/core/units.hpp"
#include "apogee/models/atmosphere.hpp"
#include "apogee/models/paper_model.hpp"

namespace apogee {
namespace {

constexpr double kAtm = units::kPascalPerAtmosphere;

TEST(DragConstant, MatchesDerivation) {
  // docs/theory/derivation.md §1: rho = 1.176624 kg/m^3, S = 0.0706858 m^2, K = 0.0374268 kg/m (7
  // and 6 significant digits: half a unit of the last digit).
  const double rho = ideal_gas_density(1.0 * kAtm, 300.0, 287.05);
  EXPECT_NEAR(rho, 1.176624, 5e-7);
  EXPECT_NEAR(cross_section_area(0.3), 0.0706858, 5e-8);
  const double K = drag_constant(0.9, rho, 0.3);
  EXPECT_NEAR(K, 0.0374268, 5e-8);
  EXPECT_NEAR(K / 200.0, 1.87134e-4, 5e-10);  // k_r of docs/theory/derivation.md §1
}

}  // namespace
}  // namespace apogee

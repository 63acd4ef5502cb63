// Nozzle (section 3.3), drag constant (Eq. 1b) and the closed-form coast (Eqs. 14-16) against
// hand-worked values of docs/theory/derivation.md §1, §2, §6 and an independent RK4 integration of
// the coast ODE.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "apogee/core/units.hpp"
#include "apogee/models/atmosphere.hpp"
#include "apogee/models/nozzle.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/paper/coast.hpp"

namespace apogee {
namespace {

constexpr double kAtm = units::kPascalPerAtmosphere;
constexpr double kG = units::kStandardGravity;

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

// ---- coast ------------------------------------------------------------------------------------

constexpr double kKr = 1.87134e-4;  // k_r of the paper case (1/m)

TEST(Coast, NoDragIsBallistic) {
  // k_r = 0: h_s = v_r^2 / (2 g), apex time v_r / g; only rounding separates them.
  for (double v_r : {1.0, 250.0, 1000.0}) {
    const Coast c(0.0, kG, v_r);
    EXPECT_NEAR(c.height(), v_r * v_r / (2.0 * kG), 1e-12 * v_r * v_r);
    EXPECT_NEAR(c.time_to_apogee(), v_r / kG, 1e-12 * v_r);
    EXPECT_NEAR(c.velocity(c.time_to_apogee()), 0.0, 1e-12 * v_r);
    EXPECT_NEAR(c.height_at(0.5 * v_r / kG), 0.375 * v_r * v_r / kG, 1e-12 * v_r * v_r);
  }
}

TEST(Coast, TinyDragTendsToBallistic) {
  // k_r v_r^2 / g = 1e-13: Eq. 16 differs from v_r^2/(2g) by a relative k_r v_r^2/(2g) = 5e-14.
  const double v_r = 300.0;
  const double k = 1e-13 * kG / (v_r * v_r);
  const Coast c(k, kG, v_r);
  EXPECT_NEAR(c.height() / (v_r * v_r / (2.0 * kG)), 1.0, 1e-12);
  EXPECT_NEAR(c.time_to_apogee() / (v_r / kG), 1.0, 1e-12);
}

TEST(Coast, HeightMatchesEq16) {
  // Eq. 16 evaluated directly: h_s = ln((k_r v_r^2 + g)/g) / (2 k_r). No cancellation for these
  // arguments (k_r v_r^2 / g ~ 5-20), so rounding only.
  for (double v_r : {500.0, 700.0, 1000.0}) {
    const Coast c(kKr, kG, v_r);
    EXPECT_NEAR(c.height(), std::log((kKr * v_r * v_r + kG) / kG) / (2.0 * kKr), 1e-9);
    EXPECT_NEAR(c.time_to_apogee(), std::atan(std::sqrt(kKr / kG) * v_r) / std::sqrt(kG * kKr),
                1e-10);
  }
}

TEST(Coast, ApexConsistency) {
  for (double v_r : {50.0, 509.01, 1500.0}) {
    const Coast c(kKr, kG, v_r);
    const double T = c.time_to_apogee();
    // height_at(T) = ln(1 / cos J_r)/k_r = Eq. 16 identically; ~1e-16 relative rounding in the
    // cos/log: tolerance 1e-10 relative.
    EXPECT_NEAR(c.height_at(T), c.height(), 1e-10 * c.height());
    // velocity(T) = sqrt(g/k_r) tan(rounding of J_r - sqrt(g k_r) T ~ 1e-16): below 1e-9 m/s.
    EXPECT_NEAR(c.velocity(T), 0.0, 1e-9);
    EXPECT_NEAR(c.velocity(0.0), v_r, 1e-12 * v_r);
    EXPECT_NEAR(c.height_at(0.0), 0.0, 1e-9);
  }
}

// Independent reference: classical RK4 for dv/dt = -k_r v^2 - g, dh/dt = v (Eq. 14a divided by
// m_r), with n fixed steps up to time T.
struct CoastState {
  double v, h;
};
CoastState rk4_coast(double k, double g, double v_r, double T, int n) {
  auto f = [&](CoastState s) { return CoastState{-k * s.v * s.v - g, s.v}; };
  CoastState s{v_r, 0.0};
  const double dt = T / n;
  for (int i = 0; i < n; ++i) {
    const CoastState k1 = f(s);
    const CoastState k2 = f({s.v + 0.5 * dt * k1.v, s.h + 0.5 * dt * k1.h});
    const CoastState k3 = f({s.v + 0.5 * dt * k2.v, s.h + 0.5 * dt * k2.h});
    const CoastState k4 = f({s.v + dt * k3.v, s.h + dt * k3.h});
    s.v += dt / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
    s.h += dt / 6.0 * (k1.h + 2.0 * k2.h + 2.0 * k3.h + k4.h);
  }
  return s;
}

TEST(Coast, AgreesWithRk4Integration) {
  // RK4 with dt ~ 1e-3 s: global error ~ dt^4 |d^5 v/dt^5| T ~ 1e-10 m (the time scale of the
  // coast is 1/sqrt(g k_r) ~ 23 s), far below the 1e-6 m / 1e-8 m/s tolerances, which themselves
  // are far below any modelling error (the paper's k_r = 0 coast differs by km).
  for (double v_r : {200.0, 509.01, 1000.0}) {
    const Coast c(kKr, kG, v_r);
    const double T = c.time_to_apogee();
    const int n = static_cast<int>(T / 1e-3);
    const CoastState apex = rk4_coast(kKr, kG, v_r, T, n);
    EXPECT_NEAR(apex.v, 0.0, 1e-8) << "v_r = " << v_r;
    EXPECT_NEAR(apex.h, c.height(), 1e-6) << "v_r = " << v_r;
    for (double frac : {0.1, 0.4, 0.8}) {
      const CoastState mid = rk4_coast(kKr, kG, v_r, frac * T, n);
      EXPECT_NEAR(mid.v, c.velocity(frac * T), 1e-8);
      EXPECT_NEAR(mid.h, c.height_at(frac * T), 1e-6);
    }
    // Drag matters here: the ballistic height is larger by more than a kilometre at 509 m/s.
    EXPECT_LT(c.height(), v_r * v_r / (2.0 * kG));
  }
}

}  // namespace
}  // namespace apogee

// The closed-form coast (Eqs. 14-16, paper/coast.hpp) against the ballistic limits, the
// hand-worked values of docs/theory/derivation.md §6 and an independent RK4 integration of the
// coast ODE.
#include <gtest/gtest.h>

#include <cmath>

#include "apogee/core/units.hpp"
#include "apogee/paper/coast.hpp"

namespace apogee {
namespace {

constexpr double kG = units::kStandardGravity;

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

// The closed-form constant-q burn (Eqs. 5-9) against its defining properties: the mass program
// hits m_r at t_r, the flow is Eq. 5, and the velocity solves Eq. 1a (finite differences and an
// independent RK4 integration).
#include <gtest/gtest.h>

#include "support/paper_case.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "apogee/core/error.hpp"
#include "apogee/core/units.hpp"
#include "apogee/models/atmosphere.hpp"
#include "apogee/models/nozzle.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/paper/constant_q.hpp"

namespace apogee {
namespace {

constexpr double kG = units::kStandardGravity;

// The paper case (docs/theory/derivation.md §1): m_r = 200 kg, T_c 2500 K, p_c 100 atm, Cd 0.9, d
// 0.3 m.
using testing_support::paper_model;

struct Case {
  double r, q;
};
// q near the optima of docs/theory/derivation.md §12, plus a slow and a fast burn.
const std::vector<Case> kCases = {{4, 368.545}, {6, 407.787}, {8, 442.292}, {4, 150.0}, {8, 900.0}};

TEST(ConstantQ, MassReachesBurnoutMassAtBurnTime) {
  for (const Case& c : kCases) {
    const PaperModel m = paper_model(c.r);
    const ConstantQBurn burn(m, c.q);
    // Eq. 6 at Eq. 7: (m_o + c) e^{-g t_r/v_j} - c with c = K q^2/g ~ 300-3000 kg: cancellation
    // of terms up to ~15 m_r, so rounding ~ 1e-15 relative; tolerance 1e-12.
    EXPECT_NEAR(burn.mass(burn.burn_time()) / m.m_r, 1.0, 1e-12);
    EXPECT_NEAR(burn.mass(0.0) / m.m_o, 1.0, 1e-14);
    // Eq. 7 written out directly.
    const double Kq2 = m.K * c.q * c.q;
    EXPECT_NEAR(burn.burn_time(), m.v_j / kG * std::log((m.m_o * kG + Kq2) / (m.m_r * kG + Kq2)),
                1e-10 * burn.burn_time());
  }
}

TEST(ConstantQ, MassFlowIsEq5AndMinusDmDt) {
  for (const Case& c : kCases) {
    const PaperModel m = paper_model(c.r);
    const ConstantQBurn burn(m, c.q);
    const double t_r = burn.burn_time();
    for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const double t = f * t_r;
      const double mass = burn.mass(t);
      const double eq5 = (mass * m.g + m.K * c.q * c.q) / m.v_j;
      EXPECT_NEAR(burn.mass_flow(t), eq5, 1e-13 * eq5);
      // q stays constant: sqrt((mdot v_j - m g)/K) = q, Eq. 4b (rounding of a difference of
      // terms of similar size: 1e-10 relative).
      EXPECT_NEAR(std::sqrt((burn.mass_flow(t) * m.v_j - mass * m.g) / m.K), c.q, 1e-10 * c.q);
      // Central difference of Eq. 6, step 1e-2 s: truncation dt^2 |m'''|/6 with
      // m''' = -(g/v_j)^2 mdot ~ 3e-4 mdot: 5e-9 relative; rounding 1e-16 m/dt ~ 1e-11 relative.
      const double h = 1e-2;
      const double fd = -(burn.mass(t + h) - burn.mass(t - h)) / (2.0 * h);
      EXPECT_NEAR(fd, eq5, 1e-7 * eq5);
    }
  }
}

TEST(ConstantQ, VelocityStartsAtRest) {
  for (const Case& c : kCases) {
    const ConstantQBurn burn(paper_model(c.r), c.q);
    // m(0) = m_o up to an ulp, so L(0) ~ 1e-16 and v(0) ~ q 1e-16.
    EXPECT_NEAR(burn.velocity(0.0), 0.0, 1e-9);
    EXPECT_EQ(burn.velocity_at_mass(burn.model().m_o), 0.0);
  }
}

TEST(ConstantQ, VelocityMatchesEq8InTermsOfX) {
  // Eq. 8a-b with x itself (the paper's form, v_j -> -v_j): fine while x is moderate (r = 4).
  // Pow of a number near 1 to the power ~10: relative rounding ~1e-14 in x; tolerance 1e-10.
  const PaperModel m = paper_model(4);
  const double q = 368.545;
  const ConstantQBurn burn(m, q);
  const double Kq2 = m.K * q * q;
  for (double f : {0.1, 0.3, 0.6, 1.0}) {
    const double mass = burn.mass(f * burn.burn_time());
    const double x =
        std::pow(mass * (m.m_o * m.g + Kq2) / (m.m_o * (mass * m.g + Kq2)), -2.0 * m.v_j / q);
    EXPECT_NEAR(burn.velocity_at_mass(mass), q * (x - 1.0) / (x + 1.0), 1e-10 * q);
  }
}

TEST(ConstantQ, VelocitySolvesEq1a) {
  // m dv/dt = mdot v_j - K v^2 - m g with dv/dt from Richardson-extrapolated central
  // differences (step 0.02 s, O(h^4) truncation ~ 1e-10 of the acceleration; rounding
  // 1e-16 v / h ~ 1e-11 m/s^2). The residual is scaled by the thrust per unit mass
  // mdot v_j / m ~ 10-60 m/s^2: tolerance 1e-8.
  for (const Case& c : kCases) {
    const PaperModel m = paper_model(c.r);
    const ConstantQBurn burn(m, c.q);
    for (double f : {0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.98}) {
      const double t = f * burn.burn_time();
      auto D = [&](double h) { return (burn.velocity(t + h) - burn.velocity(t - h)) / (2.0 * h); };
      const double h = 0.02;
      const double dvdt = (4.0 * D(0.5 * h) - D(h)) / 3.0;
      const double mass = burn.mass(t);
      const double v = burn.velocity(t);
      const double thrust_acc = burn.mass_flow(t) * m.v_j / mass;
      const double rhs = thrust_acc - m.K * v * v / mass - m.g;
      EXPECT_NEAR(dvdt, rhs, 1e-8 * thrust_acc)
          << "r = " << c.r << ", q = " << c.q << ", t = " << t;
    }
  }
}

// Independent reference: RK4 on (m, v, h) with dm/dt = -(m g + K q^2)/v_j (Eq. 5) and Eq. 1a.
TEST(ConstantQ, BurnoutAgreesWithRk4) {
  for (const Case& c : kCases) {
    const PaperModel m = paper_model(c.r);
    const ConstantQBurn burn(m, c.q);
    const double t_r = burn.burn_time();
    const double Kq2 = m.K * c.q * c.q;
    struct S {
      double m, v, h;
    };
    auto f = [&](S s) {
      const double mdot = (s.m * m.g + Kq2) / m.v_j;
      return S{-mdot, (mdot * m.v_j - m.K * s.v * s.v - s.m * m.g) / s.m, s.v};
    };
    const int n = 20000;  // dt ~ 0.01 s; RK4 error ~ dt^4 ~ 1e-8 of the scales: negligible
    const double dt = t_r / n;
    S s{m.m_o, 0.0, 0.0};
    for (int i = 0; i < n; ++i) {
      const S k1 = f(s);
      const S k2 = f({s.m + 0.5 * dt * k1.m, s.v + 0.5 * dt * k1.v, s.h + 0.5 * dt * k1.h});
      const S k3 = f({s.m + 0.5 * dt * k2.m, s.v + 0.5 * dt * k2.v, s.h + 0.5 * dt * k2.h});
      const S k4 = f({s.m + dt * k3.m, s.v + dt * k3.v, s.h + dt * k3.h});
      s.m += dt / 6.0 * (k1.m + 2.0 * k2.m + 2.0 * k3.m + k4.m);
      s.v += dt / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
      s.h += dt / 6.0 * (k1.h + 2.0 * k2.h + 2.0 * k3.h + k4.h);
    }
    // RK4 at dt ~ 0.01 s is accurate to ~1e-9 relative; 20-node Gauss-Legendre to ~1e-12.
    // Tolerances 1e-7 relative leave margin for both.
    EXPECT_NEAR(s.m / m.m_r, 1.0, 1e-9);
    const BurnoutState b = burn.burnout();
    EXPECT_NEAR(b.v_r, s.v, 1e-7 * s.v) << "r = " << c.r << ", q = " << c.q;
    EXPECT_NEAR(b.h_r, s.h, 1e-7 * s.h) << "r = " << c.r << ", q = " << c.q;
    // Eq. 9: v_r ~ q, with 1 - v_r/q = 2/(x_r + 1) > 0.
    EXPECT_LT(b.v_r, c.q);
  }
}

TEST(ConstantQ, NoOverflowForHugeX) {
  // Mass ratio 1000 and small q. L = ln x = (2 v_j/q) ln[(g + K q^2/m)/(g + K q^2/m_o)] peaks near
  // q = e sqrt(g m_r/K) at ~4 v_j / (e sqrt(g m_r/K)): for the paper's vehicle (m_r = 200 kg)
  // that is ~1e2, but for K/m_r 500 times larger (m_r = 1 kg, d = 3 m) it is ~1.8e3, and the
  // paper's x = e^L overflows a double. q tanh(L/2) must stay finite, with v_r = q.
  const PaperModel base = paper_model(4);
  struct Vehicle {
    double m_r, K;
  };
  for (const Vehicle veh : {Vehicle{200.0, base.K}, Vehicle{1.0, 100.0 * base.K}}) {
    PaperModel m = base;
    m.m_r = veh.m_r;
    m.m_o = 1000.0 * veh.m_r;
    m.K = veh.K;
    double L_max = 0.0;
    for (double q : {2.0, 4.4, 10.0, 20.0, 60.0}) {
      const ConstantQBurn burn(m, q);
      const double L_r = burn.log_x(m.m_r);
      ASSERT_TRUE(std::isfinite(L_r));
      L_max = std::max(L_max, L_r);
      const double t_r = burn.burn_time();
      EXPECT_TRUE(std::isfinite(t_r) && t_r > 0.0);
      for (double f : {0.0, 0.001, 0.01, 0.5, 1.0}) {
        const double v = burn.velocity(f * t_r);
        EXPECT_TRUE(std::isfinite(v)) << "q = " << q << ", t = " << f * t_r;
        EXPECT_GE(v, -1e-9);
        EXPECT_LE(v, q);
      }
      const BurnoutState b = burn.burnout();
      EXPECT_TRUE(std::isfinite(b.v_r) && std::isfinite(b.h_r) && b.h_r > 0.0);
      if (L_r > 40.0) {
        EXPECT_NEAR(b.v_r, q, 1e-12 * q);  // tanh(L/2) = 1 to rounding
      }
    }
    if (veh.m_r == 1.0) {
      EXPECT_TRUE(std::isinf(std::exp(L_max))) << "L_max = " << L_max;  // the regime under test
    }
  }
}

TEST(ConstantQ, RejectsUndefinedInputs) {
  PaperModel m = paper_model(4);
  EXPECT_THROW(ConstantQBurn(m, 0.0), PhysicsError);
  EXPECT_THROW(ConstantQBurn(m, -1.0), PhysicsError);
  m.K = 0.0;
  EXPECT_THROW(ConstantQBurn(m, 300.0), PhysicsError);
}

}  // namespace
}  // namespace apogee

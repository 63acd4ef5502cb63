// The paper's implicit scheme (Eq. 17) converges at second order to exact solutions: the
// closed-form constant-q burn, the drag-free rocket equation, and (by Richardson) itself.
#include <gtest/gtest.h>

#include "support/paper_case.hpp"

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "apogee/core/units.hpp"
#include "apogee/models/atmosphere.hpp"
#include "apogee/models/nozzle.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/paper/constant_flow.hpp"
#include "apogee/paper/constant_q.hpp"
#include "apogee/paper/implicit_scheme.hpp"
#include "apogee/paper/optimum.hpp"

namespace apogee {
namespace {

using testing_support::paper_model;

// Observed order from errors at N and 2N.
double order(double e_coarse, double e_fine) {
  return std::log2(std::abs(e_coarse / e_fine));
}

TEST(Implicit, ConstantQConvergesAtSecondOrderToClosedForm) {
  // Reference: the closed form (Eq. 8) with h_r by 20-node Gauss-Legendre (error ~ 1e-11 m,
  // negligible against the scheme's ~1e-2 m at N = 400). Second order: error ratio 4 per halving;
  // the measured order must be in [1.9, 2.1] (the O(dt^3) remainder moves it by ~1/N).
  const double q_opt[] = {368.545, 407.787, 442.292};
  const double r[] = {4, 6, 8};
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(r[i]);
    const ConstantQBurn burn(m, q_opt[i]);
    const BurnoutState exact = burn.burnout();
    double ev[3], eh[3];
    const int N[3] = {100, 200, 400};
    for (int k = 0; k < 3; ++k) {
      const BurnoutState b = integrate_implicit(m, burn, N[k]);
      EXPECT_NEAR(b.t_r, exact.t_r, 1e-12 * exact.t_r);
      ev[k] = b.v_r - exact.v_r;
      eh[k] = b.h_r - exact.h_r;
    }
    // docs/theory/derivation.md §5: with N = 100 the relative error is 2e-6 to 1.4e-5.
    EXPECT_LT(std::abs(ev[0]) / exact.v_r, 3e-5);
    EXPECT_LT(std::abs(eh[0]) / exact.h_r, 3e-5);
    for (int k = 0; k < 2; ++k) {
      const double pv = order(ev[k], ev[k + 1]);
      const double ph = order(eh[k], eh[k + 1]);
      std::cout << "[implicit constant-q] r = " << r[i] << " N = " << N[k] << ": order v_r " << pv
                << ", h_r " << ph << " (e_v = " << ev[k] << " m/s, e_h = " << eh[k] << " m)\n";
      EXPECT_GE(pv, 1.9);
      EXPECT_LE(pv, 2.1);
      EXPECT_GE(ph, 1.9);
      EXPECT_LE(ph, 2.1);
    }
  }
}

TEST(Implicit, ConstantFlowApogeeConvergesAtSecondOrder) {
  // No closed form: Richardson order p = log2((A_2N - A_N)/(A_4N - A_2N)) from N, 2N, 4N, 8N
  // (two estimates), at the numerical optima of docs/theory/derivation.md §12.
  const double mdot[] = {6.183, 8.589, 11.017};
  const double r[] = {4, 6, 8};
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(r[i]);
    double A[4];
    const int N0 = 50;
    for (int k = 0; k < 4; ++k) {
      A[k] = constant_flow_implicit_trajectory(m, mdot[i], N0 << k).apogee_m;
    }
    for (int k = 0; k < 2; ++k) {
      const double p = order(A[k + 1] - A[k], A[k + 2] - A[k + 1]);
      std::cout << "[implicit constant-flow] r = " << r[i] << " N = " << (N0 << k)
                << ": Richardson order of the apogee " << p << "\n";
      EXPECT_GE(p, 1.9);
      EXPECT_LE(p, 2.1);
    }
    // The extrapolated apogee agrees with the independent DOP853 apogee (docs/theory/derivation.md
    // §12) at the ODE optimum (33009.8 / 44762.7 / 53445.5 m, printed to 0.1 m; mdot is given to
    // 1e-3 kg/s, which at a flat maximum changes the apogee by far less than 0.05 m).
    const double ode[] = {33009.8, 44762.7, 53445.5};
    const double extrapolated = (4.0 * A[3] - A[2]) / 3.0;
    EXPECT_NEAR(extrapolated, ode[i], 0.1);
  }
}

// K = 0: m dv/dt = mdot v_j - m g at m = m_o - mdot t integrates to
// v(t) = v_j ln(m_o/m) - g t and h(t) = v_j [t - (m/mdot) ln(m_o/m)] - g t^2/2.
TEST(Implicit, DragFreeConstantFlowMatchesRocketEquation) {
  for (double r : {2.0, 4.0, 8.0}) {
    PaperModel m = paper_model(r);
    m.K = 0.0;
    const double mdot = 2.0 * m.m_o * m.g / m.v_j;  // lift-off thrust-to-weight 2
    const ConstantFlowProgram prog(m, mdot);
    const double t_r = prog.burn_time();
    const double v_exact = m.v_j * std::log(m.m_o / m.m_r) - m.g * t_r;
    const double h_exact =
        m.v_j * (t_r - m.m_r / mdot * std::log(m.m_o / m.m_r)) - 0.5 * m.g * t_r * t_r;
    double ev[4], eh[4];
    for (int k = 0; k < 4; ++k) {
      const int N = 25 << k;
      ImplicitSeries series;
      const BurnoutState b = integrate_implicit(m, prog, N, &series);
      ev[k] = b.v_r - v_exact;
      eh[k] = b.h_r - h_exact;
      // With K = 0 the scheme is the midpoint rule for the thrust term:
      // |error| <= t_r dt^2 max|f''| / 24 with f = mdot v_j / m, f'' = 2 mdot^3 v_j / m^3.
      const double dt = t_r / N;
      const double bound =
          t_r * dt * dt / 24.0 * 2.0 * mdot * mdot * mdot * m.v_j / std::pow(m.m_r, 3);
      EXPECT_LE(std::abs(ev[k]), bound) << "r = " << r << ", N = " << N;
      EXPECT_GT(std::abs(ev[k]), 0.0);
      // Every node: same bound on [0, t_n] (the node error grows monotonically).
      for (std::size_t n = 0; n < series.t.size(); n += 5) {
        const double t = series.t[n];
        const double mass = m.m_o - mdot * t;
        const double v = m.v_j * std::log(m.m_o / mass) - m.g * t;
        EXPECT_LE(std::abs(series.v[n] - v), bound + 1e-9);
      }
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(order(ev[k], ev[k + 1]), 1.9) << "r = " << r;
      EXPECT_LE(order(ev[k], ev[k + 1]), 2.1) << "r = " << r;
      EXPECT_GE(order(eh[k], eh[k + 1]), 1.9) << "r = " << r;
      EXPECT_LE(order(eh[k], eh[k + 1]), 2.1) << "r = " << r;
    }
  }
}

// The scheme's exact slope (docs/theory/derivation.md §5.1) against central differences of the
// scheme itself, at three flows of each paper case. Step 1e-5 mdot: the truncation error (third
// derivative times delta^2 / 6) is ~1e-11 relative, the round-off eps h / delta ~1e-11; 1e-7
// leaves room and still fails for any wrong term (dropping d(1/dt)/dmdot changes the slope by
// O(1)). The burnout state is integrate_implicit's to the bit.
TEST(Implicit, FlowSlopeMatchesFiniteDifferences) {
  const double r[] = {4, 6, 8};
  const double mdot_opt[] = {6.183, 8.589, 11.017};
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(r[i]);
    for (double factor : {0.9, 1.0, 1.6}) {
      const double mdot = factor * mdot_opt[i];
      const int N = 100;
      ImplicitSeries slope_nodes, nodes;
      const ImplicitFlowSlope d = constant_flow_implicit_slope(m, mdot, N, &slope_nodes);
      const BurnoutState b = integrate_implicit(m, ConstantFlowProgram(m, mdot), N, &nodes);
      EXPECT_EQ(d.burnout.v_r, b.v_r);
      EXPECT_EQ(d.burnout.h_r, b.h_r);
      EXPECT_EQ(d.burnout.t_r, b.t_r);
      // The nodes (the constant-flow loads read them) are integrate_implicit's to the bit.
      EXPECT_EQ(slope_nodes.t, nodes.t);
      EXPECT_EQ(slope_nodes.m, nodes.m);
      EXPECT_EQ(slope_nodes.mass_flow, nodes.mass_flow);
      EXPECT_EQ(slope_nodes.v, nodes.v);
      EXPECT_EQ(slope_nodes.h, nodes.h);
      EXPECT_EQ(slope_nodes.t.size(), static_cast<std::size_t>(N) + 1);
      const double delta = 1e-5 * mdot;
      const BurnoutState up = integrate_implicit(m, ConstantFlowProgram(m, mdot + delta), N);
      const BurnoutState down = integrate_implicit(m, ConstantFlowProgram(m, mdot - delta), N);
      const double fd_v = (up.v_r - down.v_r) / (2.0 * delta);
      const double fd_h = (up.h_r - down.h_r) / (2.0 * delta);
      EXPECT_NEAR(d.dv_r_dmdot / fd_v, 1.0, 1e-7) << "r = " << r[i] << ", mdot " << mdot;
      EXPECT_NEAR(d.dh_r_dmdot / fd_h, 1.0, 1e-7) << "r = " << r[i] << ", mdot " << mdot;
    }
  }
}

// Flights stepped side by side (fly_together, fly_halved) are the flights alone, to the bit:
// the error estimates fly that way, and the reported numbers must not depend on it.
TEST(Implicit, FlightsSideBySideAreTheFlightsAlone) {
  const PaperModel m = paper_model(4);
  const auto expect_same = [](const BurnoutState& a, const BurnoutState& b) {
    EXPECT_EQ(a.t_r, b.t_r);
    EXPECT_EQ(a.v_r, b.v_r);
    EXPECT_EQ(a.h_r, b.h_r);
  };
  const auto expect_same_nodes = [](const ImplicitSeries& a, const ImplicitSeries& b) {
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.m, b.m);
    EXPECT_EQ(a.mass_flow, b.mass_flow);
    EXPECT_EQ(a.v, b.v);
    EXPECT_EQ(a.h, b.h);
  };
  const ConstantQBurn burn(m, 368.5);
  for (const int n : {1, 7, 50}) {
    ImplicitSeries fine_nodes, coarse_nodes, fine_alone, coarse_alone;
    ImplicitFlight fine(m, burn, 2 * n, &fine_nodes);
    ImplicitFlight coarse(m, burn, n, &coarse_nodes);
    fly_halved(fine, coarse);
    ASSERT_TRUE(fine.done() && coarse.done());
    expect_same(fine.burnout(), integrate_implicit(m, burn, 2 * n, &fine_alone));
    expect_same(coarse.burnout(), integrate_implicit(m, burn, n, &coarse_alone));
    expect_same_nodes(fine_nodes, fine_alone);
    expect_same_nodes(coarse_nodes, coarse_alone);  // its times are the fine ones' even ones
  }
  // Only one program's unflown flights at 2n and n intervals.
  const ConstantQBurn other_burn(m, 368.5);
  ImplicitFlight fine(m, burn, 100, nullptr);
  ImplicitFlight wrong_count(m, burn, 40, nullptr);
  ImplicitFlight wrong_program(m, other_burn, 50, nullptr);
  ImplicitFlight half_flown(m, burn, 50, nullptr);
  half_flown.step();
  EXPECT_THROW(fly_halved(fine, wrong_count), std::invalid_argument);
  EXPECT_THROW(fly_halved(fine, wrong_program), std::invalid_argument);
  EXPECT_THROW(fly_halved(fine, half_flown), std::invalid_argument);
  EXPECT_THROW(ImplicitFlight(m, burn, 0, nullptr), std::invalid_argument);
  // A flight keeps a reference to its program: it cannot be built from a temporary.
  static_assert(!std::is_constructible_v<ImplicitFlight<ConstantQBurn>, const PaperModel&,
                                         ConstantQBurn&&, int, ImplicitSeries*>);
  // Two flows, the shorter flight first or second.
  const ConstantFlowProgram slow(m, 6.0), fast(m, 6.5);
  for (const auto& [n_slow, n_fast] : {std::pair{100, 50}, std::pair{33, 100}}) {
    ImplicitFlight a(m, slow, n_slow, nullptr);
    ImplicitFlight b(m, fast, n_fast, nullptr);
    fly_together(a, b);
    expect_same(a.burnout(), integrate_implicit(m, slow, n_slow));
    expect_same(b.burnout(), integrate_implicit(m, fast, n_fast));
  }
}

TEST(Implicit, ThrowsWhenThrustIsBelowWeight) {
  const PaperModel m = paper_model(4);
  const ConstantFlowProgram prog(m, 0.5 * m.m_o * m.g / m.v_j);
  EXPECT_THROW(integrate_implicit(m, prog, 100), PhysicsError);
}

}  // namespace
}  // namespace apogee

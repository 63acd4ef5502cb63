// The paper's approximate constant-flow solution (Eqs. 10-13) against the implicit scheme as
// truth, and the domain of the approximation (Eq. 11a real at launch).
#include <gtest/gtest.h>

#include "support/paper_case.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "apogee/core/error.hpp"
#include "apogee/core/units.hpp"
#include "apogee/models/atmosphere.hpp"
#include "apogee/models/nozzle.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/paper/constant_flow.hpp"
#include "apogee/paper/implicit_scheme.hpp"

namespace apogee {
namespace {

using testing_support::paper_model;

// phi_o mdot v_j - m_o g written out from Eqs. 10b and 11b (uncorrected q_r, q_o).
double launch_margin(const PaperModel& m, double mdot, FlowCorrection c) {
  const double thrust = mdot * m.v_j;
  const double q_o = std::sqrt((thrust - m.m_o * m.g) / m.K);
  const double q_r = std::sqrt((thrust - m.m_r * m.g) / m.K);
  const double phi_o = c.phi_r - c.c_a * std::sqrt((q_r - q_o) / q_r);
  return phi_o * thrust - m.m_o * m.g;
}

TEST(ApproximateFlow, VelocityErrorAgainstImplicitScheme) {
  // Truth: the implicit scheme with N = 4000 steps (second order; its relative error at N = 100
  // is <= 1.4e-5, so at N = 4000 it is ~1e-8: negligible against errors of several percent).
  //
  // Measured (this test prints them): max |v_approx - v_true| / v_r =
  //   r = 4: 6.57 %, r = 6: 6.24 %, r = 8: 5.84 %  (v_r the true burnout speed),
  // each at t/t_r = 0.22-0.24, i.e. the 5.8-6.7 % of docs/theory/derivation.md §4.5, below the
  // paper's "about 10 %". The band [3 %, 10 %] brackets both published statements with margin for
  // the choice of v_r (approximate vs true burnout speed differ by < 1 %).
  const double r[] = {4, 6, 8};
  const double mdot[] = {6.334, 8.666,
                         10.967};  // docs/theory/derivation.md §10.6, approximate optimum
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(r[i]);
    const ApproximateConstantFlowBurn approx(m, mdot[i]);
    ImplicitSeries truth;
    integrate_implicit(m, ConstantFlowProgram(m, mdot[i]), 4000, &truth);
    const double v_r = truth.v.back();
    double worst = 0.0;
    double t_worst = 0.0;
    for (std::size_t n = 0; n < truth.t.size(); ++n) {
      const double e = std::abs(approx.velocity(truth.t[n]) - truth.v[n]) / v_r;
      if (e > worst) {
        worst = e;
        t_worst = truth.t[n];
      }
    }
    const double t_r = truth.t.back();
    std::cout << "[approximate flow] r = " << r[i] << ", mdot = " << mdot[i]
              << " kg/s: max |dv|/v_r = " << 100.0 * worst << " % at t/t_r = " << t_worst / t_r
              << ", burnout v approx " << approx.burnout_velocity() << " vs true " << v_r
              << " m/s\n";
    ::testing::Test::RecordProperty("max_velocity_error_percent_r" + std::to_string(int(r[i])),
                                    std::to_string(100.0 * worst));
    EXPECT_GE(worst, 0.03);
    EXPECT_LE(worst, 0.10);
    EXPECT_LT(t_worst, t_r / 3.0) << "the error is largest early in the burn";
    // Eq. 13 burnout speed against the true one: docs/theory/derivation.md §4.4 gives the ratio
    // true/q_r = 1.003/1.006/1.008 at the optimum, so within 1.5 %.
    EXPECT_NEAR(approx.burnout_velocity() / v_r, 1.0, 0.015);
    EXPECT_NEAR(approx.burn_time(), t_r, 1e-12 * t_r);
  }
}

TEST(ApproximateFlow, PhiIsEq11b) {
  // phi(m_r) = phi_r and phi(m_o) = phi_r - C_a sqrt((q_r - q_o)/q_r), linear in m.
  const PaperModel m = paper_model(6);
  const FlowCorrection c;
  const ApproximateConstantFlowBurn a(m, 8.666, c);
  EXPECT_NEAR(a.phi(m.m_r), c.phi_r, 1e-15);
  const double A =
      std::sqrt((a.q_burnout_uncorrected() - a.q_launch_uncorrected()) / a.q_burnout_uncorrected());
  EXPECT_NEAR(a.phi(m.m_o), c.phi_r - c.c_a * A, 1e-14);
  EXPECT_NEAR(a.phi(0.5 * (m.m_o + m.m_r)), c.phi_r - 0.5 * c.c_a * A, 1e-14);
  // Eq. 13: v_r = sqrt((phi_r mdot v_j - m_r g)/K), and its inverse.
  const double v_r = std::sqrt((c.phi_r * 8.666 * m.v_j - m.m_r * m.g) / m.K);
  EXPECT_NEAR(a.burnout_velocity(), v_r, 1e-10 * v_r);
  EXPECT_NEAR(ApproximateConstantFlowBurn::mass_flow_for_burnout_velocity(m, v_r, c.phi_r), 8.666,
              1e-12 * 8.666);
  EXPECT_NEAR(a.velocity(0.0), 0.0, 1e-12);
}

TEST(ApproximateFlow, ConstructorThrowsOutsideItsDomain) {
  for (double r : {4.0, 6.0, 8.0}) {
    const PaperModel m = paper_model(r);
    const double liftoff = m.m_o * m.g / m.v_j;
    EXPECT_THROW(ApproximateConstantFlowBurn(m, 0.9 * liftoff), PhysicsError);
    EXPECT_THROW(ApproximateConstantFlowBurn(m, liftoff), PhysicsError);
    // Lift-off but phi_o mdot v_j < m_o g: Eq. 11a is not real at launch.
    EXPECT_THROW(ApproximateConstantFlowBurn(m, 1.1 * liftoff), PhysicsError);
    PaperModel no_drag = m;
    no_drag.K = 0.0;
    EXPECT_THROW(ApproximateConstantFlowBurn(no_drag, 3.0 * liftoff), PhysicsError);
  }
}

TEST(ApproximateFlow, MinimumMassFlowIsWherePhiOThrustEqualsWeight) {
  const FlowCorrection c;
  for (double r : {4.0, 6.0, 8.0}) {
    const PaperModel m = paper_model(r);
    const double mdot_min = ApproximateConstantFlowBurn::minimum_mass_flow(m, c);
    // Root to ~1 ulp in mdot; the margin has slope ~ v_j per kg/s, so |f| ~ 1e-15 v_j mdot.
    // Tolerance 1e-9 of the weight.
    EXPECT_NEAR(launch_margin(m, mdot_min, c), 0.0, 1e-9 * m.m_o * m.g);
    // Sign change across the root, from the independent formula.
    EXPECT_LT(launch_margin(m, mdot_min * (1.0 - 1e-6), c), 0.0);
    EXPECT_GT(launch_margin(m, mdot_min * (1.0 + 1e-6), c), 0.0);
    // docs/theory/derivation.md §4.2: the model needs T/W_0 >~ 1.27-1.28.
    const double tw = mdot_min * m.v_j / (m.m_o * m.g);
    EXPECT_GT(tw, 1.26);
    EXPECT_LT(tw, 1.29);
    EXPECT_NO_THROW(ApproximateConstantFlowBurn(m, mdot_min * (1.0 + 1e-9), c));
    EXPECT_THROW(ApproximateConstantFlowBurn(m, mdot_min * (1.0 - 1e-6), c), PhysicsError);
  }
}

}  // namespace
}  // namespace apogee

// Each corrected derivative of Eqs. 20-28 (stationarity.hpp) against Richardson-extrapolated
// central finite differences of the function it differentiates.
//
// Finite differences: D(h) = (f(x+h) - f(x-h)) / 2h, R = (4 D(h/2) - D(h)) / 3, so the
// truncation is O(h^4) and the rounding ~ eps |f| / h. With h = 1e-3 x the truncation is
// ~ (1e-3)^4 |f^(5)| x^4 ~ 1e-12 relative and the rounding ~ 1e-16 / 1e-3 = 1e-13 relative to
// |f| / x. Tolerances below are 1e-7 relative (plus an absolute floor of 1e-9 |f|/x where the
// derivative can vanish), which is >= 1e5 times the FD error budget yet far smaller than any of
// the paper's misprints (23b: 10-18 %, 24: factor q, 26b: 4 %, 21: factor 2).
#include <gtest/gtest.h>

#include "support/paper_case.hpp"

#include <cmath>
#include <functional>
#include <vector>

#include "apogee/core/quadrature.hpp"
#include "apogee/core/units.hpp"
#include "apogee/models/atmosphere.hpp"
#include "apogee/models/nozzle.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/paper/coast.hpp"
#include "apogee/paper/constant_flow.hpp"
#include "apogee/paper/constant_q.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/paper/stationarity.hpp"

namespace apogee {
namespace {

using testing_support::paper_model;

double richardson_fd(const std::function<double(double)>& f, double x, double h) {
  auto D = [&](double s) { return (f(x + s) - f(x - s)) / (2.0 * s); };
  return (4.0 * D(0.5 * h) - D(h)) / 3.0;
}

constexpr double kRel = 1e-7;

// Optima of docs/theory/derivation.md (q_opt of §9.6, the approximate v_r root of §10.6; table
// §12).
const double kRatios[] = {4, 6, 8};
const double kQOpt[] = {368.545, 407.787, 442.292};
const double kVrOpt[] = {509.01, 611.34, 697.78};
const double kScales[] = {0.6, 1.0, 1.5};

// ---- constant q --------------------------------------------------------------------------------

TEST(StationarityConstantQ, SensitivityAtFixedTime) {
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(kRatios[i]);
    for (double s : kScales) {
      const double q = s * kQOpt[i];
      // Fixed t inside the burn for every perturbed q (t_r decreases with q: use the t_r of
      // q(1 + 1e-3) as the scale).
      const double t_r = ConstantQBurn(m, q * 1.001).burn_time();
      for (double f : {0.05, 0.3, 0.7, 0.99}) {
        const double t = f * t_r;
        const ConstantQSensitivity d = constant_q_sensitivity(m, q, t);
        const double h = 1e-3 * q;
        const double dm =
            richardson_fd([&](double x) { return ConstantQBurn(m, x).mass(t); }, q, h);
        const double dv =
            richardson_fd([&](double x) { return ConstantQBurn(m, x).velocity(t); }, q, h);
        EXPECT_NEAR(d.dm_dq, dm, kRel * std::abs(dm) + 1e-9 * m.m_o / q)
            << "r = " << kRatios[i] << ", q = " << q << ", t = " << t;
        EXPECT_NEAR(d.dv_dq, dv, kRel * std::abs(dv) + 1e-9)
            << "r = " << kRatios[i] << ", q = " << q << ", t = " << t;
      }
    }
  }
}

TEST(StationarityConstantQ, BurnTimeAndBurnoutVelocity) {
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(kRatios[i]);
    for (double s : kScales) {
      const double q = s * kQOpt[i];
      const double h = 1e-3 * q;
      const double dt =
          richardson_fd([&](double x) { return ConstantQBurn(m, x).burn_time(); }, q, h);
      EXPECT_NEAR(constant_q_burn_time_derivative(m, q), dt, kRel * std::abs(dt));
      EXPECT_LT(dt, 0.0);
      const double dv =
          richardson_fd([&](double x) { return ConstantQBurn(m, x).burnout_velocity(); }, q, h);
      EXPECT_NEAR(constant_q_burnout_velocity_derivative(m, q), dv, kRel * std::abs(dv));
      // docs/theory/derivation.md §9.5: dv_r/dq ~ 1 (v_r ~ q).
      EXPECT_NEAR(dv, 1.0, 0.01);
    }
  }
}

TEST(StationarityConstantQ, CoastHeightDerivativeIsCorrectedEq21) {
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(kRatios[i]);
    for (double s : kScales) {
      const double v_r = s * kVrOpt[i];
      const double fd =
          richardson_fd([&](double v) { return Coast(m.k_r(), m.g, v).height(); }, v_r, 1e-3 * v_r);
      EXPECT_NEAR(coast_height_derivative(m, v_r), fd, kRel * fd);
    }
  }
}

TEST(StationarityConstantQ, PrintedEq21IsTwiceTheTrueDerivative) {
  // The paper prints dh_s/dv_r = 2 v_r / (k_r v_r^2 + g). Against FD of Eq. 16 it is off by
  // exactly a factor 2 (to the FD accuracy, 1e-7 here), at every v_r.
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(kRatios[i]);
    for (double s : kScales) {
      const double v_r = s * kVrOpt[i];
      const double fd =
          richardson_fd([&](double v) { return Coast(m.k_r(), m.g, v).height(); }, v_r, 1e-3 * v_r);
      const double printed = 2.0 * v_r / (m.k_r() * v_r * v_r + m.g);
      EXPECT_NEAR(printed / fd, 2.0, 2.0 * kRel);
      EXPECT_GT(std::abs(printed - fd), 0.4 * fd);  // not a rounding matter
    }
  }
}

TEST(StationarityConstantQ, AltitudeDerivativeMatchesFdOfApogee) {
  // h(q) = h_r (Gauss-Legendre) + h_s. The analytic dh/dq applies the rule to dv/dq on the
  // same nodes, while FD differentiates a rule whose nodes move with t_r(q); the two differ by
  // the rule's error, at round-off for 20 nodes. Apogee ~5e4 m,
  // so FD rounding is ~1e-16 * 5e4 / 0.4 ~ 1e-11. |dh/dq| reaches ~100 m/(m/s) away from the
  // optimum and ~0 at it: tolerance 1e-7 relative + 1e-6 m/(m/s) absolute.
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(kRatios[i]);
    for (double s : kScales) {
      const double q = s * kQOpt[i];
      const double fd = richardson_fd(
          [&](double x) { return constant_q_trajectory(m, x).apogee_m; }, q, 1e-3 * q);
      const AltitudeDerivative d = constant_q_altitude_derivative(m, q);
      EXPECT_NEAR(d.total(), fd, kRel * std::abs(fd) + 1e-6)
          << "r = " << kRatios[i] << ", q = " << q;
      // Sign: a maximum near q_opt, so rising below and falling above.
      if (s < 1.0) {
        EXPECT_GT(fd, 1.0);
      }
      if (s > 1.0) {
        EXPECT_LT(fd, -1.0);
      }
    }
  }
}

// The search's fused pass (one tanh(L/2) per node for both integrands) gives the trajectory of
// constant_q_trajectory to the bit, and the Eq. 20b integral of the per-node sensitivities of
// constant_q_sensitivity (its own L by log_x, not log_x_at, and scalar exps and logs where the
// pass uses exp_each and log_each: 1e-12) at every scale of q.
TEST(StationarityConstantQ, FusedApogeeAndSlopeEqualTheSeparatePasses) {
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(kRatios[i]);
    for (double s : kScales) {
      const double q = s * kQOpt[i];
      const ConstantQApogeeSlope fused = constant_q_apogee_and_slope(m, q);
      const Trajectory t = constant_q_trajectory(m, q);
      EXPECT_EQ(fused.trajectory.apogee_m, t.apogee_m);
      EXPECT_EQ(fused.trajectory.burnout_altitude_m, t.burnout_altitude_m);
      EXPECT_EQ(fused.trajectory.burnout_velocity_m_s, t.burnout_velocity_m_s);
      const ConstantQBurn burn(m, q);
      const double integral = burn.integrate_over_burn(burn.burn_time(), [&](const BurnNode& node) {
        return constant_q_sensitivity(m, q, node.t).dv_dq;
      });
      EXPECT_NEAR(fused.slope.integral, integral, 1e-12 * std::abs(integral));
    }
  }
}

// ---- approximate constant flow ------------------------------------------------------------------

// v_r points of the approximate model: 0.6 x the optimum lies below the smallest v_r the model
// admits (phi_o mdot v_j > m_o g; v_min ~ 450 m/s at r = 4), so the lowest point is 1.05 v_min
// (the domain edge of docs/theory/derivation.md §4.2), then the optimum and 1.5 x the optimum.
std::vector<double> flow_points(const PaperModel& m, double v_opt, FlowCorrection c) {
  const double mdot_min = ApproximateConstantFlowBurn::minimum_mass_flow(m, c);
  const double v_min = std::sqrt((c.phi_r * mdot_min * m.v_j - m.m_r * m.g) / m.K);
  return {std::max(0.6 * v_opt, 1.05 * v_min), v_opt, 1.5 * v_opt};
}

double flow_of(const PaperModel& m, double v_r, FlowCorrection c) {
  return ApproximateConstantFlowBurn::mass_flow_for_burnout_velocity(m, v_r, c.phi_r);
}

TEST(StationarityApproximateFlow, SensitivityAtFixedTime) {
  const FlowCorrection c;
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(kRatios[i]);
    for (double v_r : flow_points(m, kVrOpt[i], c)) {
      // Step 1e-4 v_r: at 1.05 v_min the model's domain edge is 5 % away; A = sqrt(...) has a
      // derivative singular there, so the step stays well inside.
      const double h = 1e-4 * v_r;
      const double t_r = ApproximateConstantFlowBurn(m, flow_of(m, v_r * 1.001, c), c).burn_time();
      for (double f : {0.05, 0.3, 0.7, 0.99}) {
        const double t = f * t_r;
        const FlowSensitivity d = approximate_flow_sensitivity(m, v_r, c, t);
        auto burn = [&](double x) { return ApproximateConstantFlowBurn(m, flow_of(m, x, c), c); };
        const double dm = richardson_fd([&](double x) { return burn(x).mass(t); }, v_r, h);
        const double dq = richardson_fd(
            [&](double x) {
              const auto b = burn(x);
              return b.q(b.mass(t));
            },
            v_r, h);
        const double dv = richardson_fd([&](double x) { return burn(x).velocity(t); }, v_r, h);
        // Rounding with h = 1e-4 v_r: ~1e-12 relative; tolerance as the constant-q case.
        EXPECT_NEAR(d.dm_dvr, dm, kRel * std::abs(dm) + 1e-9 * m.m_o / v_r)
            << "r = " << kRatios[i] << ", v_r = " << v_r << ", t = " << t;
        EXPECT_NEAR(d.dq_dvr, dq, kRel * std::abs(dq) + 1e-9)
            << "r = " << kRatios[i] << ", v_r = " << v_r << ", t = " << t;
        EXPECT_NEAR(d.dv_dvr, dv, kRel * std::abs(dv) + 1e-9)
            << "r = " << kRatios[i] << ", v_r = " << v_r << ", t = " << t;
      }
    }
  }
}

// The Eq. 20b integral computes its nodes' logs and exps all at once (exp_each, log_each): it
// equals the Gauss-Legendre integral of approximate_flow_sensitivity node by node (scalar exp
// and log) to 1e-13 relative (a few ulp per node, times the sensitivity's conditioning).
TEST(StationarityApproximateFlow, IntegralOfAllNodesAtOnceEqualsNodeByNode) {
  const FlowCorrection c;
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(kRatios[i]);
    for (double v_r : flow_points(m, kVrOpt[i], c)) {
      const double t_r = ApproximateConstantFlowBurn(m, flow_of(m, v_r, c), c).burn_time();
      const double by_node = gauss_legendre(
          [&](double t) { return approximate_flow_sensitivity(m, v_r, c, t).dv_dvr; }, 0.0, t_r);
      const double at_once = approximate_flow_altitude_derivative(m, v_r, c).integral;
      EXPECT_NEAR(at_once, by_node, 1e-13 * std::abs(by_node))
          << "r = " << kRatios[i] << ", v_r = " << v_r;
    }
  }
}

TEST(StationarityApproximateFlow, BurnTimeDerivative) {
  const FlowCorrection c;
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(kRatios[i]);
    for (double v_r : flow_points(m, kVrOpt[i], c)) {
      const double fd = richardson_fd(
          [&](double x) { return ApproximateConstantFlowBurn(m, flow_of(m, x, c), c).burn_time(); },
          v_r, 1e-4 * v_r);
      EXPECT_NEAR(approximate_flow_burn_time_derivative(m, v_r, c), fd, kRel * std::abs(fd));
      EXPECT_LT(fd, 0.0);
    }
  }
}

TEST(StationarityApproximateFlow, AltitudeDerivativeMatchesFdOfApogee) {
  // As the constant-q case: the node-motion discrepancy is at the rule's error; |dh/dv_r| up to
  // ~30 (docs/theory/derivation.md §10.6). Tolerance 1e-7 relative + 1e-6 m/(m/s).
  const FlowCorrection c;
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(kRatios[i]);
    for (double v_r : flow_points(m, kVrOpt[i], c)) {
      const double fd = richardson_fd([&](double x) { return approximate_flow_apogee(m, x, c); },
                                      v_r, 1e-4 * v_r);
      const AltitudeDerivative d = approximate_flow_altitude_derivative(m, v_r, c);
      EXPECT_NEAR(d.total(), fd, kRel * std::abs(fd) + 1e-6)
          << "r = " << kRatios[i] << ", v_r = " << v_r;
    }
    // At the root of docs/theory/derivation.md §10.6 (printed to 0.01 m/s) the derivative nearly
    // vanishes: |dh/dv_r| <= |h''| * 0.005 with |h''| well below 1 m/(m/s)^2.
    EXPECT_NEAR(approximate_flow_altitude_derivative(m, kVrOpt[i], c).total(), 0.0, 5e-3);
  }
}

}  // namespace
}  // namespace apogee

// The optimum of each strategy (optimum.hpp): the NLopt search and the root of the corrected
// Eq. 19 agree, the optimum is a maximum, and the tables of docs/theory/derivation.md §12 are
// reproduced.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <vector>

#include <boost/math/tools/minima.hpp>

#include "apogee/core/error.hpp"
#include "apogee/core/scalar_search.hpp"
#include "apogee/core/units.hpp"
#include "apogee/models/atmosphere.hpp"
#include "apogee/models/nozzle.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/paper/coast.hpp"
#include "apogee/paper/implicit_scheme.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/paper/stationarity.hpp"

namespace apogee {
namespace {

constexpr double kAtm = units::kPascalPerAtmosphere;

PaperModel make_model(double mass_ratio, double cd, double diameter, double p_c_atm) {
  const double v_j = ideal_jet_velocity({2500.0, p_c_atm * kAtm, 1.4, 287.05}, kAtm);
  const double rho = ideal_gas_density(kAtm, 300.0, 287.05);
  return {mass_ratio * 200.0, 200.0, v_j, drag_constant(cd, rho, diameter),
          units::kStandardGravity};
}
PaperModel paper_model(double r) {
  return make_model(r, 0.9, 0.3, 100.0);
}

struct SpecPoint {
  double r, cd, d, p_c;
};
std::vector<SpecPoint> spread() {
  std::vector<SpecPoint> out;
  for (double r : {2.0, 4.0, 6.0, 8.0, 10.0}) {
    for (double cd : {0.5, 0.9, 1.2}) {
      for (double d : {0.1, 0.3, 1.0}) {
        for (double p : {20.0, 100.0}) {
          out.push_back({r, cd, d, p});
        }
      }
    }
  }
  return out;
}

// The product's search (LD_LBFGS on the values and the slope dh/dq) and the Eq. 19 root zero the
// same slope, so they must agree to round-off: 1e-10. The independent check is a derivative-free
// search (Brent's method, Boost.Math, on the values alone). Why 1e-6 for it: near the maximum
// h(q) = h* - |h''| dq^2 / 2, so a search that compares values rounded to eps h can only resolve
// dq ~ sqrt(2 eps h / |h''|). For these specs that is ~1e-8 q..1e-7 q (the test prints it); the
// discrepancy between the quadrature of the slope and the derivative of the quadrature of the
// apogee is at the rule's error (20-node Gauss-Legendre: round-off). 1e-6 is therefore a safe bound
// that still fails if the slope were wrong (the misprinted Eq. 21 alone moves the root by 7-12 %).
TEST(OptimumConstantQ, SearchAndStationarityRootAgreeOverSpread) {
  // The values are quadratures of h, the slope a quadrature of dh/dq. The two differ by the
  // quadrature error, which the 20-node rule holds at round-off (Simpson's 64 panels moved the
  // maximum of the values from the zero of the slope by up to ~2e-6 for the heaviest drag here).
  const SolverSettings s;
  double worst_gap = 0.0, worst_resolution = 0.0;
  int on_bound = 0;
  for (const SpecPoint& p : spread()) {
    const PaperModel m = make_model(p.r, p.cd, p.d, p.p_c);
    const ConstantQOptimum o = optimize_constant_q(m, s);
    SCOPED_TRACE(::testing::Message() << "r = " << p.r << ", Cd = " << p.cd << ", d = " << p.d
                                      << ", p_c = " << p.p_c << " atm");
    ASSERT_TRUE(o.search.converged()) << o.search.status;
    if (o.search.on_bound()) {
      // Low drag and a small mass ratio (r = 2, Cd 0.5, d 0.1 m): h(q) rises monotonically
      // towards the impulsive burn (q -> inf), so there is no interior maximum. Then the search
      // must stop at the UPPER bound, dh/dq must still be positive there, and no root exists.
      ++on_bound;
      std::cout << "[optimum constant-q] no interior optimum: r = " << p.r << ", Cd = " << p.cd
                << ", d = " << p.d << ", p_c = " << p.p_c << "\n";
      EXPECT_TRUE(o.search.at_upper_bound);
      EXPECT_GT(constant_q_altitude_derivative(m, o.q_hi).total(), 0.0);
      EXPECT_FALSE(o.root.found);
      continue;
    }
    ASSERT_TRUE(o.root.found) << o.root.message;
    const double q = o.search.x;
    EXPECT_LT(std::abs(o.root.x - q) / q, 1e-10);
    // The root is solved in the sign change the search saw; a bracket grown independently from
    // 5 % above the optimum holds the same root. Both are TOMS 748 to 1.8e-15, but the slope's
    // own round-off makes the root unique only to eps |terms of Eq. 20b| / |h''|: up to 1.3e-14 q
    // on the near-impulsive burns (r = 2, d = 0.1 m; measured), so 1e-13. Either root is a sign
    // change of dh/dq at 1e-12 q.
    const auto slope = [&](double x) { return constant_q_altitude_derivative(m, x).total(); };
    const ScalarRoot independent = find_descending_root_near(slope, o.q_lo, o.q_hi, 1.05 * q, 1.25);
    ASSERT_TRUE(independent.found) << independent.message;
    EXPECT_NEAR(o.root.x, independent.x, 1e-13 * q);
    EXPECT_GT(slope(o.root.x * (1.0 - 1e-12)), 0.0);
    EXPECT_LT(slope(o.root.x * (1.0 + 1e-12)), 0.0);
    EXPECT_LT(o.root.evaluations, independent.evaluations);
    EXPECT_LE(o.search.evaluations, 25);  // BOBYQA took 15-30 here; the paper cases take 6
    const auto values_only = boost::math::tools::brent_find_minima(
        [&](double x) { return -constant_q_trajectory(m, x).apogee_m; }, std::max(o.q_lo, 0.8 * q),
        std::min(o.q_hi, 1.25 * q), std::numeric_limits<double>::digits / 2);
    const double gap = std::abs(o.root.x - values_only.first) / q;
    EXPECT_LT(gap, 1e-6);
    // The resolution estimate sqrt(2 eps h / |h''|) / q, h'' by central differences.
    const double dq = 1e-2 * q;
    const double h0 = constant_q_trajectory(m, q).apogee_m;
    const double hp = constant_q_trajectory(m, q + dq).apogee_m;
    const double hm = constant_q_trajectory(m, q - dq).apogee_m;
    const double h2 = (hp - 2.0 * h0 + hm) / (dq * dq);
    EXPECT_LT(h2, 0.0);
    // The optimum is a maximum: 1 % either side is lower (by ~|h''| (0.01 q)^2 / 2, far above
    // rounding).
    EXPECT_LT(hp, h0);
    EXPECT_LT(hm, h0);
    const double resolution =
        std::sqrt(2.0 * std::numeric_limits<double>::epsilon() * h0 / std::abs(h2)) / q;
    worst_gap = std::max(worst_gap, gap);
    worst_resolution = std::max(worst_resolution, resolution);
  }
  // Only low-drag r = 2 specs stop on the bound: (Cd 0.5, d 0.1 m) at both pressures, where h(q)
  // rises to the impulsive limit, and (Cd 0.9, d 0.1 m, 20 atm), whose optimum lies ABOVE the
  // default upper bound 2 v_j ln r (see DefaultQBoundMissesOptimumAboveTwiceImpulsiveLimit).
  EXPECT_LE(on_bound, 3);
  std::cout << "[optimum constant-q] " << on_bound << " of " << spread().size()
            << " specs without interior optimum; worst relative search/root gap " << worst_gap
            << ", worst resolution sqrt(2 eps h/|h''|)/q " << worst_resolution << "\n";
}

TEST(OptimumConstantFlow, ApproximateSearchAndRootAgreeOverSpread) {
  // Same argument as the constant-q case for the approximate model's h(v_r).
  const SolverSettings s;
  int available = 0, on_bound = 0;
  double worst_gap = 0.0, worst_flow_ratio = 0.0;
  for (const SpecPoint& p : spread()) {
    const PaperModel m = make_model(p.r, p.cd, p.d, p.p_c);
    const ConstantFlowOptimum o = optimize_constant_flow(m, s);
    SCOPED_TRACE(::testing::Message() << "r = " << p.r << ", Cd = " << p.cd << ", d = " << p.d
                                      << ", p_c = " << p.p_c << " atm");
    ASSERT_TRUE(o.search.converged()) << o.search.status;
    const double mdot = o.search.x;
    const double h0 = constant_flow_implicit_trajectory(m, mdot, s.intervals).apogee_m;
    if (o.search.on_bound()) {
      // As for constant q: no interior maximum for the lowest-drag r = 2 specs; the apogee is
      // still rising at the upper bound.
      ++on_bound;
      std::cout << "[optimum constant-flow] no interior optimum: r = " << p.r << ", Cd = " << p.cd
                << ", d = " << p.d << ", p_c = " << p.p_c << "\n";
      EXPECT_TRUE(o.search.at_upper_bound);
      EXPECT_LT(constant_flow_implicit_trajectory(m, 0.99 * mdot, s.intervals).apogee_m, h0);
      continue;
    }
    // The numerical optimum is a maximum of the implicit apogee.
    EXPECT_LT(constant_flow_implicit_trajectory(m, 1.01 * mdot, s.intervals).apogee_m, h0);
    EXPECT_LT(constant_flow_implicit_trajectory(m, 0.99 * mdot, s.intervals).apogee_m, h0);
    if (o.approximate_unavailable) {
      continue;
    }
    ++available;
    // An NLopt search on the approximate h(v_r) itself, independent of the root, inside the
    // approximate model's domain (flows above minimum_mass_flow, Eq. 13 for v_r).
    const double v_root = o.approximate_root.x;
    const double v_min =
        (1.0 + 1e-9) *
        std::sqrt((s.correction.phi_r *
                       ApproximateConstantFlowBurn::minimum_mass_flow(m, s.correction) * m.v_j -
                   m.m_r * m.g) /
                  m.K);
    const ScalarOptimum search =
        maximize_bounded([&](double v_r) { return approximate_flow_apogee(m, v_r, s.correction); },
                         std::max(0.85 * v_root, v_min), std::min(1.15 * v_root, m.ideal_delta_v()),
                         0.95 * v_root, s.search);
    // A local check: the approximate h(v_r) can rise again towards v_j ln r (an artefact of Eq.
    // 13, e.g. r = 4, Cd 1.2, d 0.1 m, 20 atm), so the search is confined to +/-15 % of the root.
    EXPECT_FALSE(search.on_bound());
    const double gap = std::abs(search.x - v_root) / v_root;
    worst_gap = std::max(worst_gap, gap);
    EXPECT_LT(gap, 1e-6);
    // The approximate optimum mass flow against the numerical one: docs/theory/derivation.md §4.5
    // gives 0.5-2.5 % for the paper case; over this spread it reaches ~16 % (r = 8-10 with d = 1 m
    // or low drag), a limitation of the approximation, not of the solvers. Bound: 20 %.
    const double ratio = std::abs(o.approximate_mass_flow / mdot - 1.0);
    worst_flow_ratio = std::max(worst_flow_ratio, ratio);
    EXPECT_LT(ratio, 0.20);
  }
  std::cout << "[optimum constant-flow] " << on_bound << " specs without interior optimum; "
            << "approximate model available for " << available << " of " << spread().size()
            << " specs; worst search/root gap " << worst_gap
            << ", worst |mdot_approx/mdot_num - 1| " << worst_flow_ratio << "\n";
  EXPECT_LE(on_bound, 2);
  EXPECT_GT(available, spread().size() / 2);
}

TEST(Optimum, ApogeeIncreasesWithMassRatio) {
  const SolverSettings s;
  double prev_q = 0.0, prev_flow = 0.0;
  for (double r = 2.0; r <= 10.0; r += 1.0) {
    const PaperModel m = paper_model(r);
    const double hq = optimize_constant_q(m, s).trajectory.apogee_m;
    const double hf = optimize_constant_flow(m, s).trajectory.apogee_m;
    EXPECT_GT(hq, prev_q) << "r = " << r;
    EXPECT_GT(hf, prev_flow) << "r = " << r;
    // Throttling to constant q beats a constant flow (section 3 of the paper).
    EXPECT_GT(hq, hf) << "r = " << r;
    prev_q = hq;
    prev_flow = hf;
  }
}

TEST(Optimum, ConstantQReproducesDerivationTable) {
  // docs/theory/derivation.md §12 (an independent DOP853 + Gauss-Legendre solution): q_opt to 1e-3
  // m/s, h_max to 0.1 m; half a unit of the last printed digit. The implicit scheme extrapolated by
  // Richardson (N = 100 and 50) matches the closed form within 0.01 m: its own error at N = 100 is
  // ~0.1-0.5 m and the O(dt^3) remainder after extrapolation ~1e-3 m.
  const double q_opt[] = {368.545, 407.787, 442.292};
  const double h_max[] = {35447.4, 49829.7, 61111.5};
  const double r[] = {4, 6, 8};
  for (int i = 0; i < 3; ++i) {
    const ConstantQOptimum o = optimize_constant_q(paper_model(r[i]), SolverSettings{});
    EXPECT_NEAR(o.search.x, q_opt[i], 5e-4);
    EXPECT_NEAR(o.root.x, q_opt[i], 5e-4);
    EXPECT_NEAR(o.trajectory.apogee_m, h_max[i], 0.05);
    EXPECT_NEAR(o.implicit_error.extrapolated, o.trajectory.apogee_m, 0.01);
    // The Richardson error estimate is a real estimate: the N = 100 error it predicts matches
    // the true one (closed form) within 1 %.
    const double true_error = o.implicit.apogee_m - o.trajectory.apogee_m;
    EXPECT_NEAR(o.implicit_error.error, true_error, 0.01 * std::abs(true_error) + 1e-3);
  }
}

TEST(Optimum, ConstantFlowReproducesDerivationTable) {
  const double r[] = {4, 6, 8};
  const double v_root[] = {509.01, 611.34, 697.78};    // zero of corrected dh/dv_r (m/s)
  const double mdot_root[] = {6.334, 8.666, 10.967};   // Eq. 13 there (kg/s)
  const double mdot_ode[] = {6.183, 8.589, 11.017};    // true-ODE optimum (kg/s)
  const double h_ode[] = {33009.8, 44762.7, 53445.5};  // its apogee (m)
  for (int i = 0; i < 3; ++i) {
    const PaperModel m = paper_model(r[i]);
    const ConstantFlowOptimum o = optimize_constant_flow(m, SolverSettings{});
    ASSERT_FALSE(o.approximate_unavailable.has_value()) << *o.approximate_unavailable;
    // Printed to 0.01 m/s and 0.001 kg/s: half a unit of the last digit.
    EXPECT_NEAR(o.approximate_root.x, v_root[i], 5e-3);
    EXPECT_NEAR(o.approximate_mass_flow, mdot_root[i], 5e-4);
    // Implicit N = 100 optimum: the scheme's error (~1e-5 relative) is smooth in mdot and shifts
    // the flat maximum; its apogee is within the Richardson estimate of the ODE apogee.
    const double est = std::abs(o.implicit_error.error);
    std::cout << "[optimum constant-flow] r = " << r[i] << ": mdot " << o.search.x << " kg/s (ODE "
              << mdot_ode[i] << "), apogee " << o.trajectory.apogee_m << " m (ODE " << h_ode[i]
              << "), Richardson error estimate " << o.implicit_error.error << " m, extrapolated "
              << o.implicit_error.extrapolated << " m\n";
    EXPECT_LE(std::abs(o.trajectory.apogee_m - h_ode[i]), 2.0 * est + 0.1);
    EXPECT_NEAR(o.implicit_error.extrapolated, h_ode[i], 0.1);
    // docs/theory/derivation.md §4.5: the approximate optimum flow is within 0.5-2.5 % of the true
    // one.
    EXPECT_NEAR(o.approximate_mass_flow / mdot_ode[i], 1.0, 0.03);
    // The N = 100 optimum flow is shifted from the ODE optimum by the scheme's error
    // (measured ~5e-4 kg/s); with N = 800 the shift is 64 times smaller and only the
    // printed rounding of the ODE value (5e-4 kg/s) remains.
    SolverSettings fine;
    fine.intervals = 800;
    const ConstantFlowOptimum of = optimize_constant_flow(m, fine);
    std::cout << "[optimum constant-flow] r = " << r[i] << ": N = 800 optimum mdot " << of.search.x
              << " kg/s\n";
    EXPECT_NEAR(of.search.x, mdot_ode[i], 5e-4 + 1e-4);
    EXPECT_NEAR(o.search.x, mdot_ode[i], 5e-4 + 2.0 * std::abs(o.search.x - of.search.x) + 1e-4);
  }
}

// r = 2, Cd 0.9, d 0.1 m, 20 atm: dh/dq > 0 up to q ~ 4.5 v_j ln r, then < 0 (an interior maximum
// at q ~ 5300 m/s). q is NOT bounded by v_j ln r (only v_r = q tanh(L_r/2) is), so the default
// upper bound of default_q_bounds must reach past 2 v_j ln r. With user bounds that include it,
// search and root agree as usual.
TEST(Optimum, ConstantQOptimumAboveTwiceImpulsiveLimitWithUserBounds) {
  const PaperModel m = make_model(2.0, 0.9, 0.1, 20.0);
  const SolverSettings s;
  SearchBounds b;
  b.q_lo = 2.0 * m.ideal_delta_v();
  b.q_hi = 30.0 * m.ideal_delta_v();
  const ConstantQOptimum o = optimize_constant_q(m, s, b);
  ASSERT_FALSE(o.search.on_bound());
  ASSERT_TRUE(o.root.found) << o.root.message;
  EXPECT_LT(std::abs(o.root.x - o.search.x) / o.search.x, 1e-6);
  EXPECT_GT(o.search.x, 3.0 * m.ideal_delta_v());
  const ConstantQOptimum d = optimize_constant_q(m, s);  // default bounds reach it too
  EXPECT_NEAR(d.trajectory.apogee_m, o.trajectory.apogee_m, 1e-6);
  // v_r itself respects the impulsive limit.
  EXPECT_LT(o.trajectory.burnout_velocity_m_s, m.ideal_delta_v());
}

// Regression: default_q_bounds once capped q at 2 v_j ln r, which excluded this optimum
// (q_opt ~ 4.5 v_j ln r); the cap is now 20 v_j ln r.
TEST(Optimum, DefaultQBoundsContainOptimumAboveTwiceImpulsiveLimit) {
  const PaperModel m = make_model(2.0, 0.9, 0.1, 20.0);
  const ConstantQOptimum d = optimize_constant_q(m, SolverSettings{});
  EXPECT_FALSE(d.search.on_bound());
  EXPECT_TRUE(d.root.found);
}

TEST(Optimum, BoundsExcludingTheOptimumAreReported) {
  const PaperModel m = paper_model(4);
  const SolverSettings s;
  SearchBounds b;
  b.q_lo = 200.0;
  b.q_hi = 300.0;  // q_opt = 368.5 lies above
  const ConstantQOptimum o = optimize_constant_q(m, s, b);
  EXPECT_TRUE(o.search.on_bound());
  EXPECT_TRUE(o.search.at_upper_bound);
  EXPECT_NEAR(o.search.x, 300.0, 1e-3);
  EXPECT_FALSE(o.root.found);  // dh/dq > 0 throughout: no stationary point inside
  EXPECT_FALSE(o.root.message.empty());

  SearchBounds f;
  f.mass_flow_lo = 7.0;  // the optimum 6.18 kg/s lies below
  f.mass_flow_hi = 20.0;
  const ConstantFlowOptimum of = optimize_constant_flow(m, s, f);
  EXPECT_TRUE(of.search.on_bound());
  EXPECT_TRUE(of.search.at_lower_bound);
  EXPECT_NEAR(of.search.x, 7.0, 1e-3);
}

// The constant-flow search (LD_LBFGS on the scheme's apogee and its exact slope, §5.1) against
// an independent maximisation of the same discrete apogee by its values alone (Brent's method,
// Boost.Math, no derivative): they agree to the values' resolution (~1e-7, see above), so 1e-6
// fails only if the slope were wrong. At the product's optimum the slope itself vanishes:
// |dh/dmdot| mdot / h below 1e-9.
TEST(OptimumConstantFlow, GradientSearchAgreesWithValuesOnlyBrent) {
  for (const SpecPoint& p : spread()) {
    const PaperModel m = make_model(p.r, p.cd, p.d, p.p_c);
    const SolverSettings s;
    const ConstantFlowOptimum o = optimize_constant_flow(m, s);
    SCOPED_TRACE(::testing::Message() << "r = " << p.r << ", Cd = " << p.cd << ", d = " << p.d
                                      << ", p_c = " << p.p_c << " atm");
    if (o.search.on_bound())
      continue;  // no interior optimum (light drag): covered by the bound tests
    EXPECT_LE(o.search.evaluations, 25);
    const double mdot = o.search.x;
    const auto minus_h = [&](double x) {
      return -constant_flow_implicit_trajectory(m, x, s.intervals).apogee_m;
    };
    const auto brent = boost::math::tools::brent_find_minima(
        minus_h, std::max(o.mass_flow_lo, 0.8 * mdot), std::min(o.mass_flow_hi, 1.25 * mdot),
        std::numeric_limits<double>::digits / 2);
    EXPECT_NEAR(brent.first / mdot, 1.0, 1e-6);
    const double slope = constant_flow_apogee_and_slope(m, mdot, s.intervals).slope;
    EXPECT_LT(std::abs(slope) * mdot / o.trajectory.apogee_m, 1e-9);
  }
}

// When LD_LBFGS fails (here: a slope that is never finite), the values alone decide: the search
// still finds the maximum of -(ln x - 1)^2 at x = e, and says so. With the true slope it
// locates x far below the values' resolution sqrt(eps), in fewer evaluations.
TEST(ScalarSearch, SmoothSearchFallsBackWhenTheSlopeFails) {
  const auto f = [](double x) {
    const double u = std::log(x) - 1.0;
    return ValueAndSlope{-u * u, std::numeric_limits<double>::quiet_NaN()};
  };
  const ScalarOptimum o = maximize_bounded_smooth(f, 0.1, 100.0, 1.0);
  EXPECT_NEAR(o.x, std::exp(1.0), 1e-6);
  EXPECT_NE(o.status.find("derivative-free"), std::string::npos) << o.status;
  const auto g = [](double x) {
    const double u = std::log(x) - 1.0;
    return ValueAndSlope{-u * u, -2.0 * u / x};
  };
  const ScalarOptimum og = maximize_bounded_smooth(g, 0.1, 100.0, 1.0);
  EXPECT_NEAR(og.x, std::exp(1.0), 1e-12);
  EXPECT_LT(og.evaluations, o.evaluations);
}

// The search from a near bracket finds the optimum where the wide one does: inside the bracket,
// far outside it (the bracket grows: ln 40 / ln 1.2 = 20 spreads away), and on a bound of the
// whole interval (flagged on the bound). Its point is fewer evaluations from a good start: the
// constant-flow objective of the paper's vehicle at r = 1.5 ... 12, started where
// optimize_constant_flow starts, takes 157 against 180 (measured).
TEST(ScalarSearch, TheNearSearchFindsOptimaInsideOutsideAndOnTheBounds) {
  const auto peak_at = [](double x_star) {
    return [x_star](double x) {
      const double u = std::log(x / x_star);  // not quadratic in u: secants are not exact
      return ValueAndSlope{-u * u * (1.0 + u * u), -(2.0 * u + 4.0 * u * u * u) / x};
    };
  };
  EXPECT_NEAR(maximize_bounded_smooth_near(peak_at(2.0), 0.01, 1000.0, 2.1, 1.2).x, 2.0, 4e-9);
  const ScalarOptimum far = maximize_bounded_smooth_near(peak_at(80.0), 0.01, 1000.0, 2.0, 1.2);
  EXPECT_NEAR(far.x, 80.0, 80.0 * 2e-9);  // xtol_rel 1e-9
  EXPECT_FALSE(far.on_bound());
  const ScalarOptimum low = maximize_bounded_smooth_near(peak_at(1e-4), 0.01, 1000.0, 2.0, 1.2);
  EXPECT_TRUE(low.at_lower_bound);
  EXPECT_NEAR(low.x, 0.01, 1e-8);
  const ScalarOptimum high = maximize_bounded_smooth_near(
      [](double x) {
        return ValueAndSlope{std::log(x), 1.0 / x};
      },
      0.01, 1000.0, 2.0, 1.2);
  EXPECT_TRUE(high.at_upper_bound);
  EXPECT_NEAR(high.x, 1000.0, 1e-5);
  int wide_evaluations = 0, near_evaluations = 0;
  for (double r = 1.5; r <= 12.0; r += 0.5) {
    const PaperModel m = paper_model(r);
    const ConstantFlowOptimum o = optimize_constant_flow(m, SolverSettings{});
    const auto f = [&](double mdot) {
      const FlowApogeeSlope a = constant_flow_apogee_and_slope(m, mdot, 100);
      return ValueAndSlope{a.trajectory.apogee_m, a.slope};
    };
    const ScalarOptimum wide = maximize_bounded_smooth(
        f, o.mass_flow_lo, o.mass_flow_hi, constant_flow_search_start(m, SolverSettings{}));
    EXPECT_NEAR(o.search.x, wide.x, 1e-10 * wide.x) << "r = " << r;
    wide_evaluations += wide.evaluations;
    near_evaluations += o.search.evaluations;
  }
  EXPECT_LT(near_evaluations, wide_evaluations - 10);
}

// An objective's own error leaves the search as it was thrown, not as NLopt's "nlopt failure"
// (its C++ wrapper would turn it into one), from both searches; a near bracket needs a spread
// above 1.
TEST(ScalarSearch, AnObjectivesErrorLeavesTheSearchUnchanged) {
  const auto failing = [](double x) -> ValueAndSlope {
    if (x > 2.0)
      throw PhysicsError("the test's own failure at x = 2+");
    return {x, 1.0};
  };
  for (const auto& search : {std::function<ScalarOptimum()>(
                                 [&] { return maximize_bounded_smooth(failing, 0.5, 10.0, 1.0); }),
                             std::function<ScalarOptimum()>([&] {
                               return maximize_bounded([&](double x) { return failing(x).value; },
                                                       0.5, 10.0, 1.0);
                             })}) {
    try {
      search();
      ADD_FAILURE() << "no error";
    } catch (const PhysicsError& e) {
      EXPECT_STREQ(e.what(), "the test's own failure at x = 2+");
    }
  }
  const auto peak = [](double x) { return ValueAndSlope{-x * x, -2.0 * x}; };
  EXPECT_THROW(maximize_bounded_smooth_near(peak, 0.5, 10.0, 1.0, 1.0), std::invalid_argument);
}

// With the ends of the bracket known, the root search does not evaluate them again.
TEST(ScalarSearch, ARootWithKnownEndsEvaluatesOnlyInside) {
  int calls = 0;
  const auto f = [&calls](double x) {
    ++calls;
    return std::cos(x);
  };
  const ScalarRoot r = find_root_bracketed(f, 1.0, 2.0, std::cos(1.0), std::cos(2.0));
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.x, 0.5 * M_PI, 4e-15);
  EXPECT_EQ(r.evaluations, calls);
  const ScalarRoot again = find_root_bracketed(f, 1.0, 2.0);
  EXPECT_EQ(again.evaluations, r.evaluations + 2);  // the same steps, plus the two ends
  EXPECT_EQ(again.x, r.x);
  const ScalarRoot none = find_root_bracketed(f, 2.0, 3.0, std::cos(2.0), std::cos(3.0));
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.message.find("no sign change"), std::string::npos) << none.message;
}

}  // namespace
}  // namespace apogee

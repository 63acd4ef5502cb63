// The quadrature of the paper's model (core/quadrature.hpp): Gauss-Legendre on Boost.Math's
// nodes, 20 for the reported values and 30 for their error estimate. Checked against what the
// rule must do exactly (polynomials up to degree 2n - 1), against an independent adaptive
// Gauss-Kronrod integral of the burns' velocity, and for an honest error estimate.
#include <gtest/gtest.h>

#include "support/paper_case.hpp"

#include <cmath>

#include <Eigen/Core>
#include <boost/math/quadrature/gauss_kronrod.hpp>

#include "apogee/core/quadrature.hpp"
#include "apogee/paper/constant_flow.hpp"
#include "apogee/paper/constant_q.hpp"

namespace apogee {
namespace {

using testing_support::paper_model;

// An n-node Gauss rule integrates polynomials of degree <= 2n - 1 exactly: x^k over [a, b]
// to round-off (1e-14 relative), for both rules, on an interval off the origin.
TEST(Quadrature, ExactForPolynomialsUpToDegreeTwiceTheNodesLessOne) {
  const double a = 0.5, b = 2.0;
  for (const auto& [rule, degree] : {std::pair{Quadrature::kValue, 39}, {Quadrature::kCheck, 59}}) {
    for (int k = 0; k <= degree; ++k) {
      const double exact = (std::pow(b, k + 1) - std::pow(a, k + 1)) / (k + 1);
      const double g = gauss_legendre([k](double x) { return std::pow(x, k); }, a, b, rule);
      EXPECT_NEAR(g / exact, 1.0, 1e-14) << "degree " << k;
    }
  }
}

// Several integrands over the same nodes (a fixed-size Eigen array) give each integral as alone,
// to the bit: the search's fused pass relies on it.
TEST(Quadrature, ArrayIntegrandsEqualTheSeparateIntegrals) {
  const auto f = [](double x) { return std::exp(-x) * std::sin(3.0 * x); };
  const auto g = [](double x) { return std::log1p(x * x); };
  const Eigen::Array2d both =
      gauss_legendre([&](double x) { return Eigen::Array2d(f(x), g(x)); }, 0.0, 7.0);
  EXPECT_EQ(both[0], gauss_legendre(f, 0.0, 7.0));
  EXPECT_EQ(both[1], gauss_legendre(g, 0.0, 7.0));
}

// The reference: Boost's adaptive 61-point Gauss-Kronrod on the velocity (Eq. 8a, or Eq. 12a of
// the approximate model) to 1e-14, a different rule with its own subdivision.
template <class Burn>
double reference_altitude(const Burn& burn, double t_r) {
  return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
      [&](double t) { return burn.velocity(t); }, 0.0, t_r, 15, 1e-14);
}

// h_r of constant q by 20 nodes agrees with the reference to 1e-12 relative over the paper's
// optima, a slow burn and fast ones (a near-impulsive burn of a few seconds at q = 5 v_j ln r,
// where the velocity rises to q within a few per cent of the burn), and the 30-node estimate is
// honest: the true error is below twice the estimate plus round-off (1e-13 of h_r).
TEST(Quadrature, ConstantQAltitudeAgreesWithAdaptiveGaussKronrod) {
  for (double r : {4.0, 6.0, 8.0}) {
    const PaperModel m = paper_model(r);
    for (double q : {150.0, 368.545, 442.292, 900.0, 5.0 * m.ideal_delta_v()}) {
      const ConstantQBurn burn(m, q);
      const double t_r = burn.burn_time();
      const double reference = reference_altitude(burn, t_r);
      const double value = burn.altitude(t_r);
      const double estimate = value - burn.altitude(t_r, Quadrature::kCheck);
      SCOPED_TRACE(::testing::Message() << "r = " << r << ", q = " << q << " m/s");
      EXPECT_NEAR(value, reference, 1e-12 * reference);
      EXPECT_LE(std::abs(value - reference), 2.0 * std::abs(estimate) + 1e-13 * reference);
      EXPECT_EQ(burn.burnout().h_r, value);
    }
  }
}

// The same for the approximate constant-flow burn (Eqs. 11-13) at flows about the optima.
TEST(Quadrature, ApproximateFlowAltitudeAgreesWithAdaptiveGaussKronrod) {
  for (double r : {4.0, 6.0, 8.0}) {
    const PaperModel m = paper_model(r);
    for (double factor : {1.5, 3.0, 6.0}) {
      const double mdot = factor * m.m_o * m.g / m.v_j;  // T/W at launch = factor
      const ApproximateConstantFlowBurn burn(m, mdot);
      const double t_r = burn.burn_time();
      const double reference = reference_altitude(burn, t_r);
      SCOPED_TRACE(::testing::Message() << "r = " << r << ", T/W = " << factor);
      EXPECT_NEAR(burn.altitude(t_r), reference, 1e-12 * reference);
    }
  }
}

}  // namespace
}  // namespace apogee

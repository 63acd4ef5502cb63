#pragma once
// The one quadrature of the paper's model: Gauss-Legendre with Boost.Math's nodes and weights
// (docs/derivation.md §3.5). It replaces the paper's composite Simpson rule (64 panels, 129
// nodes), whose error was 2-3e-4 m on h_r, by a rule that is exact to round-off on the burn's
// analytic integrands with 20 nodes; the same rule at 30 nodes gives the error estimate. (Both
// rules are Boost's precomputed tables.)
//
// Usage:
//   gauss_legendre(f, a, b)                        // 20 nodes: the reported value
//   gauss_legendre(f, a, b, Quadrature::kCheck)    // 30 nodes: the reference of the estimate
// f may return a double or a fixed-size Eigen array (several integrals over the same nodes).

#include <cstddef>
#include <type_traits>

#include <boost/math/quadrature/gauss.hpp>

namespace apogee {

//! The rule of an integral: kValue (20 nodes) for every reported number, kCheck (30 nodes) for
//! its error estimate, value - check.
enum class Quadrature { kValue, kCheck };

namespace detail {

template <unsigned N, class F>
auto gauss_legendre_n(F&& f, double a, double b) {
  static_assert(N % 2 == 0, "the pairing below needs an even rule (no node at the midpoint)");
  using Rule = boost::math::quadrature::gauss<double, N>;
  const auto& x = Rule::abscissa();  // the N/2 positive nodes on [-1, 1]
  const auto& w = Rule::weights();
  const double mid = 0.5 * (a + b);
  const double half = 0.5 * (b - a);
  using T = decltype(f(mid));
  T sum;
  if constexpr (std::is_arithmetic_v<T>) {
    sum = 0.0;
  } else {
    sum = T::Zero();
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = half * x[i];
    sum += w[i] * (f(mid - d) + f(mid + d));
  }
  return T(half * sum);
}

}  // namespace detail

//! Gauss-Legendre integral of f over [a, b].
template <class F>
auto gauss_legendre(F&& f, double a, double b, Quadrature rule = Quadrature::kValue) {
  return rule == Quadrature::kValue ? detail::gauss_legendre_n<20>(f, a, b)
                                    : detail::gauss_legendre_n<30>(f, a, b);
}

}  // namespace apogee

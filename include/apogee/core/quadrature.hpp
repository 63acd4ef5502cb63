#pragma once
// The one quadrature of the paper's model: Gauss-Legendre with Boost.Math's nodes and weights
// (docs/theory/derivation.md §3.5). It replaces the paper's composite Simpson rule (64 panels, 129
// nodes), whose error was 2-3e-4 m on h_r, by a rule that is exact to round-off on the burn's
// analytic integrands with 20 nodes; the same rule at 30 nodes gives the error estimate. (Both
// rules are Boost's precomputed tables.)
//
// Usage:
//   gauss_legendre(f, a, b)                        // 20 nodes: the reported value
//   gauss_legendre(f, a, b, Quadrature::kCheck)    // 30 nodes: the reference of the estimate
// f may return a double or a fixed-size Eigen array (several integrals over the same nodes).

#include <array>
#include <cstddef>
#include <type_traits>

#include <boost/math/quadrature/gauss.hpp>

namespace apogee {

//! The rule of an integral: kValue (20 nodes) for every reported number, kCheck (30 nodes) for
//! its error estimate, value - check.
enum class Quadrature { kValue, kCheck };

//! The number of nodes of a rule.
template <Quadrature rule>
inline constexpr unsigned kNodes = rule == Quadrature::kValue ? 20 : 30;

//! The N nodes of the rule on [a, b], in the order gauss_sum reads their values: mid - d_i,
//! mid + d_i for each of Boost's positive abscissas x_i (d_i = x_i (b - a)/2). For integrands
//! evaluated at all nodes at once (the vectorised exp and log of core/vector_math.hpp).
template <unsigned N>
std::array<double, N> gauss_nodes(double a, double b) {
  static_assert(N % 2 == 0, "the pairing needs an even rule (no node at the midpoint)");
  const auto& x = boost::math::quadrature::gauss<double, N>::abscissa();
  const double mid = 0.5 * (a + b);
  const double half = 0.5 * (b - a);
  std::array<double, N> nodes{};
  for (std::size_t i = 0; i < N / 2; ++i) {
    const double d = half * x[i];
    nodes[2 * i] = mid - d;
    nodes[2 * i + 1] = mid + d;
  }
  return nodes;
}

//! The rule's integral over [a, b] from the values at gauss_nodes<N>(a, b):
//! (b - a)/2 sum_i w_i (v[2i] + v[2i+1]). T is a double or a fixed-size Eigen array.
template <unsigned N, class T>
T gauss_sum(const std::array<T, N>& values, double a, double b) {
  const auto& w = boost::math::quadrature::gauss<double, N>::weights();
  T sum;
  if constexpr (std::is_arithmetic_v<T>) {
    sum = 0.0;
  } else {
    sum = T::Zero();
  }
  for (std::size_t i = 0; i < N / 2; ++i)
    sum += w[i] * (values[2 * i] + values[2 * i + 1]);
  return T(0.5 * (b - a) * sum);
}

namespace detail {

template <unsigned N, class F>
auto gauss_legendre_n(F&& f, double a, double b) {
  const std::array<double, N> nodes = gauss_nodes<N>(a, b);
  using T = std::decay_t<decltype(f(a))>;
  std::array<T, N> values;
  for (std::size_t i = 0; i < N; ++i)
    values[i] = f(nodes[i]);
  return gauss_sum<N>(values, a, b);
}

}  // namespace detail

//! Gauss-Legendre integral of f over [a, b].
template <class F>
auto gauss_legendre(F&& f, double a, double b, Quadrature rule = Quadrature::kValue) {
  return rule == Quadrature::kValue ? detail::gauss_legendre_n<kNodes<Quadrature::kValue>>(f, a, b)
                                    : detail::gauss_legendre_n<kNodes<Quadrature::kCheck>>(f, a, b);
}

}  // namespace apogee

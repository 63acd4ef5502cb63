#pragma once
#include <stdexcept>
#include <type_traits>

namespace apogee {

//! Composite Simpson's rule for the integral of f over [a, b] with `panels` (even, >= 2)
//! sub-intervals; the paper's quadrature for h_r and for the Eq. 20b integrals (ref. [5]).
template <class F>
double simpson(F&& f, double a, double b, int panels) {
  if (panels < 2 || panels % 2 != 0) {
    throw std::invalid_argument("simpson: panels must be even and >= 2");
  }
  const double dx = (b - a) / panels;
  double odd = 0.0;
  double even = 0.0;
  for (int i = 1; i < panels; ++i) {
    const double y = f(a + i * dx);
    (i % 2 != 0 ? odd : even) += y;
  }
  return dx / 3.0 * (f(a) + 4.0 * odd + 2.0 * even + f(b));
}

}  // namespace apogee

namespace apogee {

//! Composite Simpson's rule where the integrand is called as f(i, x_i) for i = 0..panels in
//! increasing order, so that it can carry a recurrence from node to node (e.g. a geometric
//! factor instead of an exp per node). Same weights as simpson(). The integrand may return a
//! double or a fixed-size Eigen array (several integrals over the same nodes, each summed in
//! the same order as alone, so each is the same to the bit).
template <class F>
auto simpson_sequential(F&& f, double a, double b, int panels) {
  if (panels < 2 || panels % 2 != 0) {
    throw std::invalid_argument("simpson: panels must be even and >= 2");
  }
  const double dx = (b - a) / panels;
  auto ends = f(0, a);
  using T = decltype(ends);
  T odd, even;
  if constexpr (std::is_arithmetic_v<T>) {
    odd = even = 0.0;
  } else {
    odd = even = T::Zero();
  }
  for (int i = 1; i < panels; ++i) {
    const T y = f(i, a + i * dx);
    (i % 2 != 0 ? odd : even) += y;
  }
  ends += f(panels, b);
  return T(dx / 3.0 * (ends + 4.0 * odd + 2.0 * even));
}

}  // namespace apogee

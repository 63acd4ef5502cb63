#pragma once
// Burn at constant q (paper section 2.1): the engine is throttled so that
// q = sqrt((mdot v_j - m g) / K) stays constant, which makes Eq. 4a separable.

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "apogee/core/quadrature.hpp"
#include "apogee/core/vector_math.hpp"
#include "apogee/models/paper_model.hpp"

namespace apogee {

//! tanh(L/2) and sech^2(L/2)/2 = 2x/(x+1)^2 (x = e^L, docs/theory/derivation.md §9.1), without
//! overflow: with e = exp(-|L|), (1 - e)/(1 + e) (the sign of L) and 2e/(1 + e)^2 (even in L),
//! from one exp and one division.
struct HalfTanh {
  double tanh_half;
  double half_sech2;
};
//! The same from e = exp(-|L|) already computed.
inline HalfTanh half_tanh(double L, double e) {
  const double inv = 1.0 / (1.0 + e);
  const double th = (1.0 - e) * inv;
  return {L < 0.0 ? -th : th, 2.0 * e * inv * inv};
}
inline HalfTanh half_tanh(double L) {
  return half_tanh(L, std::exp(-std::abs(L)));
}

//! A node of a quadrature over a constant-q burn: its time, the mass there (Eq. 6), L = ln x
//! (Eq. 8b) and tanh(L/2), sech^2(L/2)/2.
struct BurnNode {
  double t, m, L;
  HalfTanh half_tanh;
};

//! Closed-form constant-q burn, Eqs. 5-9, for a model with K > 0 and q > 0.
class ConstantQBurn {
 public:
  //! @throw PhysicsError if K <= 0 (q is undefined without drag) or q <= 0.
  ConstantQBurn(const PaperModel& model, double q);

  const PaperModel& model() const { return model_; }
  double q() const { return q_; }

  //! Mass flow at mass m, Eq. 5: (m g + K q^2) / v_j (kg/s).
  double mass_flow_at_mass(double m) const { return (m * model_.g + Kq2_) / model_.v_j; }
  //! Mass at time t, Eq. 6: (m_o + K q^2/g) exp(-g t / v_j) - K q^2 / g (kg).
  double mass(double t) const { return mass_from_decay(std::exp(decay_exponent(t))); }
  double mass_flow(double t) const { return mass_flow_at_mass(mass(t)); }
  //! Burn time, Eq. 7: (v_j/g) ln((m_o g + K q^2) / (m_r g + K q^2)) (s).
  double burn_time() const { return t_r_; }
  //! L = ln x of Eq. 8b at mass m: (2 v_j/q) ln[m_o (m g + K q^2) / (m (m_o g + K q^2))].
  double log_x(double m) const;
  //! Velocity at mass m, Eq. 8a written as q tanh(L/2) so that x = e^L cannot overflow (m/s).
  double velocity_at_mass(double m) const { return velocity_at_log_x(log_x(m)); }
  //! The same from L = log_x(m).
  double velocity_at_log_x(double L) const { return q_ * std::tanh(0.5 * L); }  // q (x-1)/(x+1)
  //! Velocity at time t (m/s). Uses (m g + K q^2) = (m_o g + K q^2) e^{-g t / v_j} (from Eq. 6)
  //! so that L = (2 v_j/q) ln(m_o/m) - 2 g t / q: one logarithm per evaluation.
  double velocity(double t) const;
  //! L = ln x at time t (same identity).
  double log_x_at(double t, double m) const {
    return log_x_from_log_ratio(t, std::log(model_.m_o / m));
  }
  //! Burnout velocity v_r = q tanh(L_r/2), exact form of Eq. 9 (m/s).
  double burnout_velocity() const { return velocity_at_mass(model_.m_r); }
  //! Altitude at time t (Eq. 3 by Gauss-Legendre quadrature, core/quadrature.hpp) (m).
  double altitude(double t, Quadrature rule = Quadrature::kValue) const;
  //! The Gauss-Legendre integral over [0, t] of f(const BurnNode&); used by the altitude and by
  //! the Eq. 20b integral. The nodes' exps and logs are computed all at once (exp_each,
  //! log_each), the same functions as mass and log_x_at.
  template <class F>
  auto integrate_over_burn(double t, F&& f, Quadrature rule = Quadrature::kValue) const;
  //! Burn time, burnout velocity and altitude (h_r by Gauss-Legendre, Eq. 3).
  BurnoutState burnout(Quadrature rule = Quadrature::kValue) const;

 private:
  PaperModel model_;
  double q_;
  double Kq2_;  // K q^2 (N)
  double t_r_;
  // The quotients the nodes of a burn share, computed once (the quadratures and the implicit
  // scheme evaluate the mass at every node).
  double c_;               // K q^2 / g (kg)
  double mo_plus_c_;       // m_o + K q^2 / g (kg)
  double two_v_j_over_q_;  // 2 v_j / q
  double two_g_over_q_;    // 2 g / q (1/s)

  // The pieces of mass(t) and log_x_at(t, m) that integrate_over_burn_n shares with them:
  // -g t / v_j, the mass from exp(-g t / v_j) (Eq. 6), L from ln(m_o/m).
  double decay_exponent(double t) const { return -model_.g * t / model_.v_j; }
  double mass_from_decay(double decay) const { return mo_plus_c_ * decay - c_; }
  double log_x_from_log_ratio(double t, double log_ratio) const {
    return two_v_j_over_q_ * log_ratio - two_g_over_q_ * t;
  }
  template <unsigned N, class F>
  auto integrate_over_burn_n(double t, F& f) const;
};

template <unsigned N, class F>
auto ConstantQBurn::integrate_over_burn_n(double t, F& f) const {
  const std::array<double, N> t_i = gauss_nodes<N>(0.0, t);
  std::array<double, N> m{}, L{}, e{};
  for (std::size_t i = 0; i < N; ++i)
    m[i] = decay_exponent(t_i[i]);
  exp_each(m.data(), m.data(), N);
  for (std::size_t i = 0; i < N; ++i) {
    m[i] = mass_from_decay(m[i]);
    L[i] = model_.m_o / m[i];
  }
  log_each(L.data(), L.data(), N);
  for (std::size_t i = 0; i < N; ++i) {
    L[i] = log_x_from_log_ratio(t_i[i], L[i]);
    e[i] = -std::abs(L[i]);
  }
  exp_each(e.data(), e.data(), N);
  using T = std::decay_t<decltype(f(BurnNode{}))>;
  std::array<T, N> values;
  for (std::size_t i = 0; i < N; ++i)
    values[i] = f(BurnNode{t_i[i], m[i], L[i], half_tanh(L[i], e[i])});
  return gauss_sum<N>(values, 0.0, t);
}

template <class F>
auto ConstantQBurn::integrate_over_burn(double t, F&& f, Quadrature rule) const {
  return rule == Quadrature::kValue ? integrate_over_burn_n<kNodes<Quadrature::kValue>>(t, f)
                                    : integrate_over_burn_n<kNodes<Quadrature::kCheck>>(t, f);
}

}  // namespace apogee

#pragma once
// Burn at constant q (paper section 2.1): the engine is throttled so that
// q = sqrt((mdot v_j - m g) / K) stays constant, which makes Eq. 4a separable.

#include <cmath>

#include "apogee/core/quadrature.hpp"
#include "apogee/models/paper_model.hpp"

namespace apogee {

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
  double mass(double t) const;
  double mass_flow(double t) const { return mass_flow_at_mass(mass(t)); }
  //! Burn time, Eq. 7: (v_j/g) ln((m_o g + K q^2) / (m_r g + K q^2)) (s).
  double burn_time() const { return t_r_; }
  //! L = ln x of Eq. 8b at mass m: (2 v_j/q) ln[m_o (m g + K q^2) / (m (m_o g + K q^2))].
  double log_x(double m) const;
  //! Velocity at mass m, Eq. 8a written as q tanh(L/2) so that x = e^L cannot overflow (m/s).
  double velocity_at_mass(double m) const;
  //! Velocity at time t (m/s). Uses (m g + K q^2) = (m_o g + K q^2) e^{-g t / v_j} (from Eq. 6)
  //! so that L = (2 v_j/q) ln(m_o/m) - 2 g t / q: one logarithm per evaluation.
  double velocity(double t) const;
  //! L = ln x at time t (same identity).
  double log_x_at(double t, double m) const {
    return 2.0 * model_.v_j / q_ * std::log(model_.m_o / m) - 2.0 * model_.g * t / q_;
  }
  //! Burnout velocity v_r = q tanh(L_r/2), exact form of Eq. 9 (m/s).
  double burnout_velocity() const { return velocity_at_mass(model_.m_r); }
  //! Altitude at time t (Eq. 3 by Gauss-Legendre quadrature, core/quadrature.hpp) (m).
  double altitude(double t, Quadrature rule = Quadrature::kValue) const;
  //! The Gauss-Legendre integral over [0, t] of f(t_i, m_i, L_i), with the mass m_i (Eq. 6)
  //! and L_i = ln x at the nodes; used by the altitude and by the Eq. 20b integral.
  template <class F>
  auto integrate_over_burn(double t, F&& f, Quadrature rule = Quadrature::kValue) const;
  //! Burn time, burnout velocity and altitude (h_r by Gauss-Legendre, Eq. 3).
  BurnoutState burnout(Quadrature rule = Quadrature::kValue) const;

 private:
  PaperModel model_;
  double q_;
  double Kq2_;  // K q^2 (N)
  double t_r_;
};

template <class F>
auto ConstantQBurn::integrate_over_burn(double t, F&& f, Quadrature rule) const {
  return gauss_legendre(
      [&](double t_i) {
        const double m = mass(t_i);
        return f(t_i, m, log_x_at(t_i, m));
      },
      0.0, t, rule);
}

}  // namespace apogee

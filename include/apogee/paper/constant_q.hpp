#pragma once
// Burn at constant q (paper section 2.1): the engine is throttled so that
// q = sqrt((mdot v_j - m g) / K) stays constant, which makes Eq. 4a separable.

#include <cmath>

#include "apogee/core/simpson.hpp"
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
  //! Altitude at time t by Simpson's rule with `panels` panels (m).
  double altitude(double t, int panels) const;
  //! Calls f(i, t_i, m_i, L_i) at the Simpson nodes t_i = i t / panels of [0, t] in order and
  //! returns Simpson's sum of the values. The Eq. 6 exponential is advanced node to node by one
  //! factor exp(-g dt / v_j) (relative drift below 1e-13 for 1e3 nodes), so each node costs
  //! one logarithm; used by the altitude and by the Eq. 20b integral.
  template <class F>
  auto integrate_over_burn(double t, int panels, F&& f) const;
  //! Burn time, burnout velocity and altitude (h_r by Simpson's rule, Eq. 3).
  BurnoutState burnout(int panels) const;

 private:
  PaperModel model_;
  double q_;
  double Kq2_;  // K q^2 (N)
  double t_r_;
};

template <class F>
auto ConstantQBurn::integrate_over_burn(double t, int panels, F&& f) const {
  const double g = model_.g;
  const double c = Kq2_ / g;
  const double decay = std::exp(-g * (t / panels) / model_.v_j);
  double e = 1.0;  // exp(-g t_i / v_j)
  return simpson_sequential(
      [&](int i, double t_i) {
        if (i > 0)
          e *= decay;
        const double m = (model_.m_o + c) * e - c;  // Eq. 6
        return f(t_i, m, log_x_at(t_i, m));
      },
      0.0, t, panels);
}

}  // namespace apogee

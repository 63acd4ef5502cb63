// The constant-q burn in closed form (constant_q.hpp, paper section 2.1): velocity, altitude and
// burnout of the throttled burn.

#include "apogee/paper/constant_q.hpp"

#include <cmath>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"

namespace apogee {

ConstantQBurn::ConstantQBurn(const PaperModel& model, double q)
    : model_(model),
      q_(q),
      Kq2_(model.K * q * q),
      c_(Kq2_ / model.g),
      mo_plus_c_(model.m_o + c_),
      two_v_j_over_q_(2.0 * model.v_j / q),
      two_g_over_q_(2.0 * model.g / q) {
  if (!(model.K > 0.0)) {
    throw PhysicsError(
        "constant q needs drag (K > 0): with K = 0, q = sqrt((mdot v_j - m g)/K) is "
        "undefined");
  }
  if (!(q > 0.0) || !std::isfinite(q)) {
    throw PhysicsError(
        fmt::format("constant q needs 0 < q < inf, got q = {}", quantity_text(q, "m/s")));
  }
  const double g = model.g;
  // Eq. 7, as log1p of the relative change so that tiny propellant loads keep their digits.
  t_r_ = model.v_j / g * std::log1p((model.m_o - model.m_r) * g / (model.m_r * g + Kq2_));
}

double ConstantQBurn::log_x(double m) const {
  const double g = model_.g;
  // ln of the bracket of Eq. 8b: ln(m_o/m) + ln((m g + K q^2)/(m_o g + K q^2)).
  const double log_ratio =
      std::log(model_.m_o / m) + std::log1p(-(model_.m_o - m) * g / (model_.m_o * g + Kq2_));
  return two_v_j_over_q_ * log_ratio;
}

double ConstantQBurn::velocity(double t) const {
  return q_ * std::tanh(0.5 * log_x_at(t, mass(t)));  // Eq. 8a
}

double ConstantQBurn::altitude(double t, Quadrature rule) const {
  // q tanh(L/2) by half_tanh: one exp instead of a tanh (half the cost), the same values as
  // the integrand of constant_q_apogee_and_slope; the absolute error stays below q eps.
  return integrate_over_burn(
      t, [this](const BurnNode& node) { return q_ * node.half_tanh.tanh_half; }, rule);
}

BurnoutState ConstantQBurn::burnout(Quadrature rule) const {
  return {t_r_, burnout_velocity(), altitude(t_r_, rule)};
}

}  // namespace apogee

// The paper's approximate constant-flow burn (constant_flow.hpp, Eqs. 10-13): its corrected q,
// velocity and altitude, burnout, the mass flow of a burnout velocity and the least mass flow
// where the model is defined.

#include "apogee/paper/constant_flow.hpp"

#include <cmath>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"
#include "apogee/core/quadrature.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/models/liftoff.hpp"

namespace apogee {

ApproximateConstantFlowBurn::ApproximateConstantFlowBurn(const PaperModel& model, double mass_flow,
                                                         FlowCorrection corr)
    : model_(model), mass_flow_(mass_flow), corr_(corr) {
  if (!(model.K > 0.0)) {
    throw PhysicsError("the approximate constant-flow solution (Eqs. 10-13) needs drag (K > 0)");
  }
  check_flow_liftoff(model, mass_flow);
  const double thrust = mass_flow * model.v_j;
  const double weight = model.m_o * model.g;
  q_o_ = std::sqrt((thrust - weight) / model.K);               // Eq. 10b at launch
  q_r_ = std::sqrt((thrust - model.m_r * model.g) / model.K);  // Eq. 10b at burnout
  A_ = std::sqrt((q_r_ - q_o_) / q_r_);
  const double phi_o = phi(model.m_o);
  if (!(phi_o * thrust > weight)) {
    throw PhysicsError(fmt::format(
        "the approximate solution needs phi_o mdot v_j > m_o g (Eq. 11a real at launch); "
        "mass flow {} gives phi_o = {}",
        quantity_text(mass_flow, "kg/s"), value_text(phi_o)));
  }
}

double ApproximateConstantFlowBurn::q(double m) const {
  return std::sqrt((phi(m) * mass_flow_ * model_.v_j - m * model_.g) / model_.K);  // Eq. 11a
}

double ApproximateConstantFlowBurn::log_x(double m) const {
  return 2.0 * model_.K * q(m) / mass_flow_ * std::log(model_.m_o / m);  // Eq. 12b, corrected
}

double ApproximateConstantFlowBurn::velocity_at_mass(double m) const {
  return q(m) * std::tanh(0.5 * log_x(m));  // Eq. 12a
}

double ApproximateConstantFlowBurn::altitude(double t, Quadrature rule) const {
  return gauss_legendre([this](double s) { return velocity(s); }, 0.0, t, rule);
}

BurnoutState ApproximateConstantFlowBurn::burnout(Quadrature rule) const {
  const double t_r = burn_time();
  return {t_r, burnout_velocity(), altitude(t_r, rule)};
}

double ApproximateConstantFlowBurn::mass_flow_for_burnout_velocity(const PaperModel& model,
                                                                   double v_r, double phi_r) {
  return (model.K * v_r * v_r + model.m_r * model.g) / (phi_r * model.v_j);  // Eq. 13
}

double ApproximateConstantFlowBurn::minimum_mass_flow(const PaperModel& model,
                                                      FlowCorrection corr) {
  // f(mdot) = phi_o(mdot) mdot v_j - m_o g is negative at the lift-off flow (phi_o = phi_r - C_a
  // < 1) and positive for large flows; phi_o is evaluated exactly as in phi().
  const double liftoff = liftoff_mass_flow(model);
  auto f = [&](double mdot) {
    const double thrust = mdot * model.v_j;
    const double q_o = std::sqrt(std::max(0.0, thrust - model.m_o * model.g) / model.K);
    const double q_r = std::sqrt((thrust - model.m_r * model.g) / model.K);
    const double phi_o = corr.phi_r - corr.c_a * std::sqrt((q_r - q_o) / q_r);
    return phi_o * thrust - model.m_o * model.g;
  };
  double hi = 2.0 * liftoff;
  for (int i = 0; i < 60 && f(hi) <= 0.0; ++i) {
    hi *= 2.0;
  }
  if (f(hi) <= 0.0) {
    throw PhysicsError("the approximate constant-flow model is not defined for any mass flow");
  }
  return solve_bracketed(f, liftoff, hi).upper;  // the upper end of the final bracket: f >= 0
}

}  // namespace apogee

#pragma once
// Burn at constant mass flow (paper section 2.2): the solid-motor case. No closed form exists;
// the paper's approximate solution freezes a corrected q (Eqs. 10-13).

#include "apogee/core/quadrature.hpp"
#include "apogee/models/paper_model.hpp"

namespace apogee {

//! The mass program of a constant-flow burn, Eq. 12c-d; usable by the implicit scheme.
class ConstantFlowProgram {
 public:
  ConstantFlowProgram(const PaperModel& model, double mass_flow)
      : m_o_(model.m_o), mass_flow_(mass_flow), t_r_((model.m_o - model.m_r) / mass_flow) {}
  double mass(double t) const { return m_o_ - mass_flow_ * t; }  // Eq. 12c
  double mass_flow(double /*t*/) const { return mass_flow_; }
  double burn_time() const { return t_r_; }  // Eq. 12d

 private:
  double m_o_, mass_flow_, t_r_;
};

//! Coefficients of the empirical correction function of Eq. 11b.
struct FlowCorrection {
  double phi_r = 0.96;  //!< phi at burnout
  double c_a = 0.25;    //!< C_a
};

//! The paper's approximate solution for a constant-flow burn, Eqs. 10-13.
//!
//! Reading of Eq. 11b (docs/theory/derivation.md §4.2): q_r and q_o inside the square root are the
//! UNCORRECTED values of Eq. 10b (phi = 1) at burnout and at launch,
//!   q_r = sqrt((mdot v_j - m_r g)/K),  q_o = sqrt((mdot v_j - m_o g)/K),
//! which makes phi explicit. The corrected q of Eq. 11a is then frozen in the integration of
//! Eq. 10a, giving Eq. 12a-b with the exponent 2 K q / mdot (Eq. 12b's printed "m" is an OCR
//! loss of the dot). The burnout velocity is Eq. 13 with a_r = phi_r.
class ApproximateConstantFlowBurn {
 public:
  //! @throw PhysicsError if K <= 0, if mdot v_j <= m_o g (no lift-off), or if the corrected
  //! q of Eq. 11a is not real at launch (phi_o mdot v_j <= m_o g).
  ApproximateConstantFlowBurn(const PaperModel& model, double mass_flow, FlowCorrection corr = {});

  const PaperModel& model() const { return model_; }
  const FlowCorrection& correction() const { return corr_; }
  double mass_flow() const { return mass_flow_; }
  double mass(double t) const { return model_.m_o - mass_flow_ * t; }          // Eq. 12c
  double burn_time() const { return (model_.m_o - model_.m_r) / mass_flow_; }  // Eq. 12d
  double q_launch_uncorrected() const { return q_o_; }
  double q_burnout_uncorrected() const { return q_r_; }
  //! sqrt((q_r - q_o)/q_r) of Eq. 11b.
  double correction_amplitude() const { return A_; }
  //! Correction function phi(m), Eq. 11b.
  double phi(double m) const {
    return corr_.phi_r - corr_.c_a * A_ * (m - model_.m_r) / (model_.m_o - model_.m_r);
  }
  //! Corrected q(m), Eq. 11a: sqrt((phi mdot v_j - m g)/K) (m/s).
  double q(double m) const;
  //! L = ln x with x of Eq. 12b (corrected exponent): (2 K q / mdot) ln(m_o / m).
  double log_x(double m) const;
  //! Approximate velocity, Eq. 12a: q tanh(L/2) (m/s).
  double velocity_at_mass(double m) const;
  double velocity(double t) const { return velocity_at_mass(mass(t)); }
  //! Burnout velocity, Eq. 13: v_r = q_r = sqrt((phi_r mdot v_j - m_r g)/K) (m/s).
  double burnout_velocity() const { return q(model_.m_r); }
  //! Altitude at time t (Eq. 3 by Gauss-Legendre quadrature, core/quadrature.hpp) (m).
  double altitude(double t, Quadrature rule = Quadrature::kValue) const;
  BurnoutState burnout(Quadrature rule = Quadrature::kValue) const;

  //! Mass flow that gives burnout velocity v_r in the approximate model (Eq. 13 inverted).
  static double mass_flow_for_burnout_velocity(const PaperModel& model, double v_r, double phi_r);
  //! Smallest mass flow for which the approximate model is defined (phi_o mdot v_j = m_o g),
  //! found by a bracketing root finder (kg/s).
  static double minimum_mass_flow(const PaperModel& model, FlowCorrection corr = {});

 private:
  PaperModel model_;
  double mass_flow_;
  FlowCorrection corr_;
  double q_o_, q_r_, A_;
};

}  // namespace apogee

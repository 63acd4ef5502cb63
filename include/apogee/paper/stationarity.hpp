#pragma once
// The stationarity condition dh/dv_r = 0 of Eq. 19 with the CORRECTED derivatives of
// Eqs. 20-28 (docs/theory/derivation.md §7-§10). The printed Eqs. 21, 23b, 24, 26a, 26b and 27
// are wrong; each correction is marked where it is implemented in stationarity.cpp.

#include "apogee/models/paper_model.hpp"
#include "apogee/paper/constant_flow.hpp"
#include "apogee/paper/optimum.hpp"

namespace apogee {

//! The terms of dh/dp, p = q (constant q) or p = v_r (approximate constant flow).
struct AltitudeDerivative {
  double integral;  //!< int_0^t_r dv/dp|_t dt by Gauss-Legendre (Eq. 20b, first term)
  double burn_end;  //!< v(t_r) dt_r/dp (Eq. 20b, Leibniz term)
  double coast;     //!< dh_s/dv_r dv_r/dp (Eq. 21 corrected)
  double total() const { return integral + burn_end + coast; }
};

//! dh/dq for the constant-q burn at q (m per m/s), Eqs. 20b, 22, 23 (23b corrected), 24
//! (corrected) and 21 (corrected), with the exact dv_r/dq (not the paper's dv_r/dq ~ 1).
AltitudeDerivative constant_q_altitude_derivative(const PaperModel& model, double q);

//! The constant-q trajectory (as constant_q_trajectory) and dh/dq (as
//! constant_q_altitude_derivative), both to the bit, from one pass over the quadrature nodes.
struct ConstantQApogeeSlope {
  Trajectory trajectory;
  AltitudeDerivative slope;
};
ConstantQApogeeSlope constant_q_apogee_and_slope(const PaperModel& model, double q);

//! Pieces of the constant-q derivative at time t, for tests against finite differences.
struct ConstantQSensitivity {
  double dm_dq;  //!< dm/dq at fixed t, Eq. 23c
  double dv_dq;  //!< dv/dq at fixed t, Eq. 22 with Eq. 23a and the corrected 23b
};
ConstantQSensitivity constant_q_sensitivity(const PaperModel& model, double q, double t);
//! dt_r/dq, Eq. 24 corrected: -2 v_j K q (m_o - m_r) / ((m_r g + K q^2)(m_o g + K q^2)).
double constant_q_burn_time_derivative(const PaperModel& model, double q);
//! dv_r/dq at m = m_r (total derivative of v_r = q tanh(L_r/2)).
double constant_q_burnout_velocity_derivative(const PaperModel& model, double q);
//! dh_s/dv_r, Eq. 21 corrected: v_r / (k_r v_r^2 + g) (the printed form has a spurious 2).
double coast_height_derivative(const PaperModel& model, double v_r);

//! dh/dv_r of the APPROXIMATE constant-flow model (Eqs. 11-13) at burnout velocity v_r,
//! Eqs. 20b, 25, 26a-b and 27 (corrected), 28, 21 (corrected); the mass flow follows from v_r
//! by Eq. 13.
AltitudeDerivative approximate_flow_altitude_derivative(const PaperModel& model, double v_r,
                                                        FlowCorrection corr);

//! Pieces of the approximate constant-flow derivative at time t.
struct FlowSensitivity {
  double dm_dvr;  //!< Eq. 26b corrected: (m - m_o) 2 K v_r / (m_r g + K v_r^2)
  double dq_dvr;  //!< Eq. 26a corrected (full derivative of Eq. 11a, including dphi/dv_r)
  double dv_dvr;  //!< Eq. 25 with Eq. 27 corrected
};
FlowSensitivity approximate_flow_sensitivity(const PaperModel& model, double v_r,
                                             FlowCorrection corr, double t);
//! dt_r/dv_r, Eq. 28 (correct as printed with q = v_r): -t_r 2 K v_r / (m_r g + K v_r^2).
double approximate_flow_burn_time_derivative(const PaperModel& model, double v_r,
                                             FlowCorrection corr);

//! Approximate-model altitude h(v_r) = h_r + h_s (Eq. 18) with the flow of Eq. 13 (m).
double approximate_flow_apogee(const PaperModel& model, double v_r, FlowCorrection corr);

}  // namespace apogee

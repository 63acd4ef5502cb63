// The paper's implicit scheme for Eq. 1a (implicit_scheme.hpp, section 2.4, Eq. 17).

#include "apogee/paper/implicit_scheme.hpp"

#include <cmath>

namespace apogee {

ImplicitFlowSlope constant_flow_implicit_slope(const PaperModel& model, double mass_flow,
                                               int intervals, ImplicitSeries* series) {
  // The node masses m^n = m_o - n (m_o - m_r) / N do not depend on the flow; the step does:
  // dt = (m_o - m_r) / (N mdot), so d(1/dt)/dmdot = (1/dt) / mdot and d(dt)/dmdot = -dt / mdot.
  const double K = model.K;
  const double mdot = mass_flow;
  const double t_r = (model.m_o - model.m_r) / mdot;  // Eq. 12d
  const double dt = t_r / intervals;
  const double inv_dt = 1.0 / dt;
  const double d_inv_dt = inv_dt / mdot;
  const double d_dt = -dt / mdot;
  double v = 0.0, dv = 0.0, h = 0.0, dh = 0.0;
  double m_prev = model.m_o;
  if (series != nullptr)
    series->start(intervals, m_prev, mdot);
  for (int n = 0; n < intervals; ++n) {
    const double t_next = (n + 1 == intervals) ? t_r : (n + 1) * dt;
    const double m_next = model.m_o - mdot * t_next;  // Eq. 12c, as ConstantFlowProgram
    const double m_k = 0.5 * (m_prev + m_next);
    // The step of integrate_implicit, so that the burnout state is the same to the bit.
    const ImplicitStep step = implicit_step(model, v, m_k, mdot, dt);
    const double B = step.B, S = step.S;
    const double v_next = step.v_next();
    check_implicit_step(step.C, v_next, t_next, m_next, mdot, mdot * model.v_j);
    // d/dmdot of Eqs. 17b-d: v^{n+1} (B + S) = C differentiated.
    const double dB = 2.0 * m_k * d_inv_dt + K * dv;
    const double dC = 4.0 * (m_k * (dv * inv_dt + v * d_inv_dt) + model.v_j) - 2.0 * K * v * dv;
    // The reciprocals hang on v alone, so the chain of dv, which bounds the step's time once
    // v's is short (implicit_step), has no division.
    const double inv_S = 1.0 / S, inv_B_plus_S = 1.0 / (B + S);
    const double dS = (B * dB + 0.5 * K * dC) * inv_S;
    const double dv_next = (dC - v_next * (dB + dS)) * inv_B_plus_S;
    h += 0.5 * dt * (v + v_next);
    dh += 0.5 * (d_dt * (v + v_next) + dt * (dv + dv_next));
    v = v_next;
    dv = dv_next;
    m_prev = m_next;
    if (series != nullptr)
      series->push(t_next, m_next, mdot, v, h);
  }
  return {{t_r, v, h}, dv, dh};
}

}  // namespace apogee

#pragma once
// The paper's implicit, Crank-Nicolson-like scheme for Eq. 1a (section 2.4, Eq. 17).

#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/models/paper_model.hpp"

namespace apogee {

//! Nodes of an implicit-scheme trajectory, for printing and for the loads. Index n = 0..N.
struct ImplicitSeries {
  std::vector<double> t, m, mass_flow, v, h;
  //! The node (t, m, mdot, v, h) appended.
  void push(double t_s, double m_kg, double mdot_kg_s, double v_m_s, double h_m) {
    t.push_back(t_s);
    m.push_back(m_kg);
    mass_flow.push_back(mdot_kg_s);
    v.push_back(v_m_s);
    h.push_back(h_m);
  }
  //! Emptied (the storage kept) for `intervals` steps, then the launch node: at rest, mass m
  //! and mass flow mdot.
  void start(int intervals, double m_kg, double mdot_kg_s) {
    for (std::vector<double>* column : {&t, &m, &mass_flow, &v, &h}) {
      column->clear();
      column->reserve(static_cast<std::size_t>(intervals) + 1);
    }
    push(0.0, m_kg, mdot_kg_s, 0.0, 0.0);
  }
};

//! True when a program gives its mass flow from its mass (ConstantQBurn::mass_flow_at_mass).
template <class Program, class = void>
struct HasMassFlowAtMass : std::false_type {};
template <class Program>
struct HasMassFlowAtMass<
    Program, std::void_t<decltype(std::declval<const Program&>().mass_flow_at_mass(0.0))>>
    : std::true_type {};

//! The program's mass flow at t, where its mass is m: from the mass when the program can (Eq. 5
//! for constant q: the same value without a second exp), else mass_flow(t).
template <class Program>
double mass_flow_of(const Program& program, double t, double m) {
  if constexpr (HasMassFlowAtMass<Program>::value) {
    return program.mass_flow_at_mass(m);
  } else {
    return program.mass_flow(t);
  }
}

//! The checks of one step of the scheme (C of Eq. 17d, v^{n+1} of Eq. 17b at t^{n+1}).
//! @throw PhysicsError if C overflowed or the velocity would become negative.
inline void check_implicit_step(double C, double v_next, double t_next, double m_next,
                                double mdot_next, double thrust_N) {
  if (!std::isfinite(C)) {
    throw PhysicsError(fmt::format(
        "the implicit scheme overflows at t = {} s (mass {} kg, mass flow {} kg/s, thrust {} "
        "N): the burn is beyond the range of doubles",
        t_next, m_next, mdot_next, thrust_N));
  }
  if (!(v_next >= 0.0)) {
    throw PhysicsError(fmt::format(
        "thrust below weight at t = {} s (mass {} kg, mass flow {} kg/s): the rocket cannot rise",
        t_next, m_next, mdot_next));
  }
}

//! The coefficients of one step of Eq. 17b-d from v^n, m^k and mdot^k (dt the step): B, C and
//! S = sqrt(B^2 + K C), so that v^{n+1} = C / (B + S). B^2 + K C is computed as
//! (2 m^k/dt)^2 + 4 K (mdot^k v_j - m^k g) + 8 K (m^k/dt) v^n, its K^2 (v^n)^2 terms cancelled
//! by hand (docs/derivation.md §5): v^n enters the square root linearly, which shortens the
//! chain of dependent operations that bounds a step's time.
struct ImplicitStep {
  double B, C, S;
  double v_next() const { return C / (B + S); }  // Eq. 17b, cancellation-free root
};
inline ImplicitStep implicit_step(const PaperModel& model, double v, double m_k, double mdot_k,
                                  double dt) {
  const double K = model.K;
  const double b = m_k / dt;                                         // kg/s
  const double C_rest = 4.0 * (mdot_k * model.v_j - m_k * model.g);  // C at v^n = 0 (N)
  return {2.0 * b + K * v,                                           // Eq. 17c
          C_rest + v * (4.0 * b - K * v),                            // Eq. 17d
          std::sqrt(4.0 * b * b + K * C_rest + 8.0 * K * b * v)};
}

//! Integrates Eq. 1a over the burn of `program` with N equal steps of the paper's scheme.
//!
//! Eq. 17a as printed writes the drag as (K/4)(v^k)^2; with v^k = (v^n + v^{n+1})/2 the
//! consistent form is K (v^k)^2 = (K/4)(v^n + v^{n+1})^2 (docs/derivation.md §5), which is
//! what Eq. 17b-d follow from and what is implemented. m^k and mdot^k are the averages of the
//! program's values at t^n and t^{n+1}. The positive root of Eq. 17b is taken in the
//! cancellation-free form v^{n+1} = C / (B + sqrt(B^2 + K C)). The altitude is the trapezoidal
//! integral of the velocities, second order like the scheme.
//!
//! `Program` provides burn_time(), mass(t) and mass_flow(t) (positive, kg/s).
//! @throw PhysicsError if the velocity would become negative (thrust below weight).
template <class Program>
BurnoutState integrate_implicit(const PaperModel& model, const Program& program, int intervals,
                                ImplicitSeries* series = nullptr) {
  const double t_r = program.burn_time();
  const double dt = t_r / intervals;
  double v = 0.0;
  double h = 0.0;
  double m_prev = program.mass(0.0);
  double mdot_prev = program.mass_flow(0.0);
  if (series != nullptr)
    series->start(intervals, m_prev, mdot_prev);
  for (int n = 0; n < intervals; ++n) {
    const double t_next = (n + 1 == intervals) ? t_r : (n + 1) * dt;
    const double m_next = program.mass(t_next);
    const double mdot_next = mass_flow_of(program, t_next, m_next);
    const double m_k = 0.5 * (m_prev + m_next);
    const double mdot_k = 0.5 * (mdot_prev + mdot_next);
    const ImplicitStep step = implicit_step(model, v, m_k, mdot_k, dt);
    const double v_next = step.v_next();
    check_implicit_step(step.C, v_next, t_next, m_next, mdot_next, mdot_k * model.v_j);
    h += 0.5 * dt * (v + v_next);
    v = v_next;
    m_prev = m_next;
    mdot_prev = mdot_next;
    if (series != nullptr)
      series->push(t_next, m_next, mdot_next, v, h);
  }
  return {t_r, v, h};
}

//! A constant-flow burn of the scheme and the derivatives of its burnout state with respect to
//! the mass flow.
struct ImplicitFlowSlope {
  BurnoutState burnout{};
  double dv_r_dmdot = 0;  //!< (m/s) per (kg/s)
  double dh_r_dmdot = 0;  //!< m per (kg/s)
};

//! integrate_implicit for ConstantFlowProgram(model, mass_flow), each step differentiated with
//! respect to the flow (forward sensitivities, docs/derivation.md §5.1): the exact derivative
//! of the scheme's burnout state at this N, not an approximation of the ODE's. With `series`,
//! its nodes too (those of integrate_implicit, to the bit; the storage is reused).
//! @throw PhysicsError as integrate_implicit.
ImplicitFlowSlope constant_flow_implicit_slope(const PaperModel& model, double mass_flow,
                                               int intervals, ImplicitSeries* series = nullptr);

}  // namespace apogee

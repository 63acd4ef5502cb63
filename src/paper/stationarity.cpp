// The stationarity condition of Eq. 19 with the corrected derivatives of Eqs. 20-28
// (stationarity.hpp, docs/theory/derivation.md §7-§10), for constant q and constant flow.

#include "apogee/paper/stationarity.hpp"

#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include "apogee/core/quadrature.hpp"
#include "apogee/core/vector_math.hpp"
#include "apogee/paper/coast.hpp"
#include "apogee/paper/constant_q.hpp"

namespace apogee {
double coast_height_derivative(const PaperModel& model, double v_r) {
  // Eq. 21 CORRECTED: d/dv_r [ln(1 + k_r v_r^2/g)/(2 k_r)] = v_r/(k_r v_r^2 + g).
  // The paper prints 2 v_r/(k_r v_r^2 + g), twice the derivative of its own Eq. 16.
  return v_r / (model.k_r() * v_r * v_r + model.g);
}

// ---- constant q -------------------------------------------------------------------------------

ConstantQSensitivity constant_q_sensitivity(const PaperModel& model, double q, double t) {
  const ConstantQBurn burn(model, q);
  const double m = burn.mass(t);
  const double Kq = model.K * q;
  const double denom_o = model.m_o * model.g + Kq * q;
  const double dm_dq = 2.0 * Kq * (m - model.m_o) / denom_o;  // Eq. 23c
  // Eq. 23a-b CORRECTED (compact form of docs/theory/derivation.md §9.3, positive v_j):
  // q dL/dq = -L + 4 K q v_j (m_o - m) / (m (m_o g + K q^2)).
  // The printed 23b has m g + K q^2 where m_o g + K q^2 belongs.
  const double L = burn.log_x(m);
  const double q_dL_dq = -L + 4.0 * Kq * model.v_j * (model.m_o - m) / (m * denom_o);
  const HalfTanh ht = half_tanh(L);
  return {dm_dq, ht.tanh_half + ht.half_sech2 * q_dL_dq};  // Eq. 22
}

double constant_q_burn_time_derivative(const PaperModel& model, double q) {
  // Eq. 24 CORRECTED: K q, not the printed K q^2 (dimensionally wrong by a factor q).
  const double Kq2 = model.K * q * q;
  return -2.0 * model.v_j * model.K * q * (model.m_o - model.m_r) /
         ((model.m_r * model.g + Kq2) * (model.m_o * model.g + Kq2));
}

namespace {

// dv_r/dq from L_r = ln x at burnout (Eq. 8b).
double burnout_velocity_derivative(const PaperModel& model, double q, double L_r) {
  const double Kq = model.K * q;
  const double Kq2 = Kq * q;
  // q dL_r/dq = -L_r + 4 K q g v_j (m_o - m_r) / ((m_o g + K q^2)(m_r g + K q^2)).
  // (docs/theory/derivation.md §9.5: the outside derivation prints K q^2 here; one power of q,
  // checked against finite differences in tests/paper/test_stationarity.cpp.)
  const double q_dL_dq = -L_r + 4.0 * Kq * model.g * model.v_j * (model.m_o - model.m_r) /
                                    ((model.m_o * model.g + Kq2) * (model.m_r * model.g + Kq2));
  const HalfTanh ht = half_tanh(L_r);
  return ht.tanh_half + ht.half_sech2 * q_dL_dq;
}

}  // namespace

double constant_q_burnout_velocity_derivative(const PaperModel& model, double q) {
  return burnout_velocity_derivative(model, q, ConstantQBurn(model, q).log_x(model.m_r));
}

ConstantQApogeeSlope constant_q_apogee_and_slope(const PaperModel& model, double q) {
  const ConstantQBurn burn(model, q);
  const double t_r = burn.burn_time();
  const double Kq = model.K * q;
  const double denom_o = model.m_o * model.g + Kq * q;
  // Both integrands at each node from its tanh(L/2): the velocity q tanh(L/2) (as
  // ConstantQBurn::altitude) and Eq. 22 with the corrected Eq. 23.
  const double slope_factor = 4.0 * Kq * model.v_j / denom_o;
  const Eigen::Array2d sums = burn.integrate_over_burn(t_r, [&](const BurnNode& node) {
    const HalfTanh& ht = node.half_tanh;
    const double q_dL_dq = -node.L + slope_factor * ((model.m_o - node.m) / node.m);
    return Eigen::Array2d(q * ht.tanh_half, ht.tanh_half + ht.half_sech2 * q_dL_dq);
  });
  // L_r once for v_r (as burnout_velocity, to the bit) and for its derivative.
  const double L_r = burn.log_x(model.m_r);
  const double v_r = burn.velocity_at_log_x(L_r);
  ConstantQApogeeSlope out;
  out.trajectory = with_coast(model, {t_r, v_r, sums[0]});
  out.slope.integral = sums[1];                                          // Eq. 20b, first term
  out.slope.burn_end = v_r * constant_q_burn_time_derivative(model, q);  // Eq. 20b, Leibniz term
  out.slope.coast =
      coast_height_derivative(model, v_r) * burnout_velocity_derivative(model, q, L_r);
  return out;
}

AltitudeDerivative constant_q_altitude_derivative(const PaperModel& model, double q) {
  return constant_q_apogee_and_slope(model, q).slope;
}

// ---- approximate constant flow ----------------------------------------------------------------

namespace {

// Everything of the approximate model that depends on v_r but not on t, with derivatives.
struct FlowDesign {
  PaperModel model;
  FlowCorrection corr;
  double v_r, mdot, dmdot, beta;  // mdot(v_r) (Eq. 13), dmdot/dv_r, beta = dmdot/mdot
  double A, dA;                   // A = sqrt((q_r - q_o)/q_r) of Eq. 11b, dA/dv_r
  ApproximateConstantFlowBurn burn;
  // The quotients every node shares, computed once.
  double c_a_over_m_p;     // C_a / (m_o - m_r) (1/kg)
  double two_K_over_mdot;  // 2 K / mdot (s/m)
  double inv_K;            // 1 / K (m/kg)

  FlowDesign(const PaperModel& m, double vr, FlowCorrection c)
      : model(m),
        corr(c),
        v_r(vr),
        mdot(ApproximateConstantFlowBurn::mass_flow_for_burnout_velocity(m, vr, c.phi_r)),
        dmdot(2.0 * m.K * vr / (c.phi_r * m.v_j)),
        beta(dmdot / mdot),
        burn(m, mdot, c),
        c_a_over_m_p(c.c_a / (m.m_o - m.m_r)),
        two_K_over_mdot(2.0 * m.K / mdot),
        inv_K(1.0 / m.K) {
    A = burn.correction_amplitude();
    const double q_o = burn.q_launch_uncorrected();
    const double q_r = burn.q_burnout_uncorrected();
    // Uncorrected reading of Eq. 11b: dq_{r,o}/dv_r = v_j mdot' / (2 K q_{r,o}).
    const double dq_o = m.v_j * dmdot / (2.0 * m.K * q_o);
    const double dq_r = m.v_j * dmdot / (2.0 * m.K * q_r);
    dA = -(dq_o * q_r - q_o * dq_r) / (2.0 * A * q_r * q_r);
  }

  // What a node at mass m needs before the exp of its L: dm/dv_r, q, dq/dv_r, L and q dL/dv_r,
  // from log_ratio = ln(m_o/m).
  struct Node {
    double dm, dq, L, q_dL;
  };
  Node node(double m, double log_ratio) const {
    // Eq. 26b CORRECTED: (m - m_o) beta, without the printed 1/phi_r.
    const double dm = (m - model.m_o) * beta;
    const double phi = burn.phi(m);
    const double dphi = -c_a_over_m_p * (dA * (m - model.m_r) + A * dm);
    const double q = std::sqrt((phi * mdot * model.v_j - m * model.g) * inv_K);  // Eq. 11a
    // Eq. 26a CORRECTED: the full derivative of Eq. 11a,
    // q' = (v_j (phi' mdot + phi mdot') - g m') / (2 K q); the printed form is dimensionally
    // inconsistent and drops phi'.
    const double dq =
        (model.v_j * (dphi * mdot + phi * dmdot) - model.g * dm) / (2.0 * model.K * q);
    const double L = two_K_over_mdot * q * log_ratio;  // Eq. 12b, corrected
    // Eq. 27 CORRECTED (positive mdot): q L' = L (q' - q beta) - (2 K q^2 / (mdot m)) m'.
    // The printed middle term has v for v_r and misses a factor 1/phi_r.
    const double q_dL = L * (dq - q * beta) - two_K_over_mdot * q * q * (dm / m);
    return {dm, dq, L, q_dL};
  }
  // dv/dv_r at a node, Eq. 25.
  static double dv_dvr(const Node& n, const HalfTanh& ht) {
    return ht.tanh_half * n.dq + ht.half_sech2 * n.q_dL;
  }

  // dm/dv_r, dq/dv_r and dv/dv_r at time t (fixed t).
  FlowSensitivity at(double t) const {
    const double m = burn.mass(t);
    const Node n = node(m, std::log(model.m_o / m));
    return {n.dm, n.dq, dv_dvr(n, half_tanh(n.L))};
  }

  // The integral of dv/dv_r over [0, t] (Eq. 20b, first term) by the Gauss-Legendre rule, the
  // nodes' logs and exps computed all at once (exp_each, log_each): the same functions as at().
  double integral(double t) const {
    constexpr unsigned N = kNodes<Quadrature::kValue>;
    const std::array<double, N> t_i = gauss_nodes<N>(0.0, t);
    std::array<double, N> m{}, r{}, e{}, values{};
    std::array<Node, N> nodes{};
    for (std::size_t i = 0; i < N; ++i) {
      m[i] = burn.mass(t_i[i]);
      r[i] = model.m_o / m[i];
    }
    log_each(r.data(), r.data(), N);
    for (std::size_t i = 0; i < N; ++i) {
      nodes[i] = node(m[i], r[i]);
      e[i] = -std::abs(nodes[i].L);
    }
    exp_each(e.data(), e.data(), N);
    for (std::size_t i = 0; i < N; ++i)
      values[i] = dv_dvr(nodes[i], half_tanh(nodes[i].L, e[i]));
    return gauss_sum<N>(values, 0.0, t);
  }
};

}  // namespace

FlowSensitivity approximate_flow_sensitivity(const PaperModel& model, double v_r,
                                             FlowCorrection corr, double t) {
  return FlowDesign(model, v_r, corr).at(t);
}

double approximate_flow_burn_time_derivative(const PaperModel& model, double v_r,
                                             FlowCorrection corr) {
  const FlowDesign d(model, v_r, corr);
  return -d.burn.burn_time() * d.beta;  // Eq. 28 with q = q_r = v_r
}

AltitudeDerivative approximate_flow_altitude_derivative(const PaperModel& model, double v_r,
                                                        FlowCorrection corr) {
  const FlowDesign d(model, v_r, corr);
  const double t_r = d.burn.burn_time();
  AltitudeDerivative out{};
  out.integral = d.integral(t_r);
  out.burn_end = d.burn.velocity(t_r) * (-t_r * d.beta);  // v(t_r) dt_r/dv_r, Eq. 28
  out.coast = coast_height_derivative(model, v_r);        // Eq. 21 corrected; v_r is the variable
  return out;
}

double approximate_flow_apogee(const PaperModel& model, double v_r, FlowCorrection corr) {
  const double mdot =
      ApproximateConstantFlowBurn::mass_flow_for_burnout_velocity(model, v_r, corr.phi_r);
  const ApproximateConstantFlowBurn burn(model, mdot, corr);
  const BurnoutState b = burn.burnout();
  return b.h_r + Coast(model.k_r(), model.g, b.v_r).height();  // Eq. 18
}

}  // namespace apogee

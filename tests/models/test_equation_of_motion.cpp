// The one equation of motion (equation_of_motion.hpp) integrated by Boost.Odeint at a tight
// tolerance reproduces each fast specialisation of it: the closed-form constant-q burn
// (Eqs. 5-9), the implicit scheme (Eq. 17) at large N, the coast (Eqs. 14-16) and the Goddard
// singular arc; and the hand-checked parts of the right-hand side itself.
#include <gtest/gtest.h>

#include "support/paper_case.hpp"

#include <cmath>

#include "apogee/models/ascent_steppers.hpp"
#include "apogee/paper/coast.hpp"
#include "apogee/paper/constant_flow.hpp"
#include "apogee/paper/constant_q.hpp"
#include "apogee/paper/goddard.hpp"
#include "apogee/paper/implicit_scheme.hpp"

namespace apogee {
namespace {

namespace odeint = boost::numeric::odeint;
using testing_support::paper_model;

// x integrated from t0 to t1 by the controlled Dormand-Prince stepper at rtol = atol = tol.
template <class Ode>
AscentState integrate(const Ode& ode, AscentState x, double t0, double t1, double tol = 1e-13) {
  odeint::integrate_adaptive(make_ascent_controlled(tol, tol), ode, x, t0, t1, 1e-4 * (t1 - t0));
  return x;
}

double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

TEST(EquationOfMotion, RateIsEq1a) {
  const PaperModel m = paper_model(4.0);
  const AscentState x(1000.0, 300.0, 600.0);
  const LocalConditions c = local_conditions(m, x);
  const AscentState r = ascent_rate(x, c, constant_mass_flow(5.0, c));
  EXPECT_EQ(r[kAltitude], 300.0);
  EXPECT_DOUBLE_EQ(r[kVelocity], (5.0 * m.v_j - m.K * 300.0 * 300.0 - 600.0 * m.g) / 600.0);
  EXPECT_EQ(r[kMass], -5.0);
  // Drag opposes the velocity when falling.
  const AscentState down(1000.0, -300.0, 600.0);
  EXPECT_DOUBLE_EQ(ascent_rate(down, local_conditions(m, down), coasting())[kVelocity],
                   (m.K * 300.0 * 300.0 - 600.0 * m.g) / 600.0);
  // The constant-q throttle holds q: T - m g = K q^2.
  const Propulsion p = constant_q_throttle(400.0, x, c);
  EXPECT_DOUBLE_EQ(p.thrust_N - 600.0 * m.g, m.K * 400.0 * 400.0);
  EXPECT_DOUBLE_EQ(p.mass_flow_kg_s * m.v_j, p.thrust_N);
}

TEST(EquationOfMotion, ClosedFormConstantQ) {
  for (const double r : {4.0, 8.0}) {
    const PaperModel m = paper_model(r);
    const ConstantQBurn burn(m, 400.0);
    const auto ode = ascent_ode(m, [](const AscentState& x, const LocalConditions& c) {
      return constant_q_throttle(400.0, x, c);
    });
    const double t_r = burn.burn_time();
    AscentState x(0.0, 0.0, m.m_o);
    double t = 0.0;
    for (int i = 1; i <= 4; ++i) {
      const double t_i = t_r * i / 4;
      x = integrate(ode, x, t, t_i);
      t = t_i;
      EXPECT_LT(rel(x[kVelocity], burn.velocity(t_i)), 1e-10) << r << " " << t_i;
      EXPECT_LT(rel(x[kMass], burn.mass(t_i)), 1e-12) << r << " " << t_i;
    }
    EXPECT_LT(rel(x[kAltitude], burn.burnout().h_r), 1e-10) << r;
  }
}

TEST(EquationOfMotion, ImplicitSchemeAtLargeN) {
  const PaperModel m = paper_model(6.0);
  const double mdot = 8.5887;
  const ConstantFlowProgram program(m, mdot);
  const auto ode = ascent_ode(m, [mdot](const AscentState&, const LocalConditions& c) {
    return constant_mass_flow(mdot, c);
  });
  const AscentState x = integrate(ode, AscentState(0.0, 0.0, m.m_o), 0.0, program.burn_time());
  EXPECT_LT(rel(x[kMass], m.m_r), 1e-12);
  // Second order: the difference falls 100-fold from N = 200 to N = 2000 and is then ~1e-10.
  double previous = 0.0;
  for (const int n : {200, 2000, 20000}) {
    const BurnoutState b = integrate_implicit(m, program, n);
    const double dv = rel(b.v_r, x[kVelocity]);
    const double dh = rel(b.h_r, x[kAltitude]);
    if (previous > 0.0) {
      EXPECT_NEAR(previous / dh, 100.0, 2.0) << n;
    }
    previous = dh;
    EXPECT_LT(std::max(dv, dh), 0.2 / (double(n) * n)) << n;  // 3.3e-6 at N = 200
  }
}

TEST(EquationOfMotion, CoastEqs14To16) {
  const PaperModel m = paper_model(4.0);
  const double v_r = 503.07;
  const Coast coast(m.k_r(), m.g, v_r);
  const auto ode =
      ascent_ode(m, [](const AscentState&, const LocalConditions&) { return coasting(); });
  const double tau_a = coast.time_to_apogee();
  const AscentState half = integrate(ode, AscentState(0.0, v_r, m.m_r), 0.0, 0.5 * tau_a);
  EXPECT_LT(rel(half[kVelocity], coast.velocity(0.5 * tau_a)), 1e-11);
  EXPECT_LT(rel(half[kAltitude], coast.height_at(0.5 * tau_a)), 1e-11);
  const AscentState top = integrate(ode, half, 0.5 * tau_a, tau_a);
  EXPECT_LT(std::abs(top[kVelocity]), 1e-9 * v_r);
  EXPECT_LT(rel(top[kAltitude], coast.height()), 1e-11);
  EXPECT_EQ(top[kMass], m.m_r);
}

TEST(EquationOfMotion, GoddardSingularArc) {
  const PaperModel m = paper_model(6.0);
  const GoddardResult r = solve_goddard(m);
  ASSERT_TRUE(r.has_arc);
  const auto ode = ascent_ode(m, [&m](const AscentState& x, const LocalConditions& c) {
    return constant_thrust(goddard_arc_thrust(m, x[kVelocity]), c);
  });
  const GoddardState& b = r.boost_end;
  // The surface does not attract: the integrator's local errors grow ~2e4-fold along the arc, so
  // the integrated arc converges to the closed form linearly in the tolerance (measured 2.3e-7,
  // 2.5e-9 and 2.7e-10 in v_r at 1e-11, 1e-13 and 1e-14).
  const AscentState x = integrate(ode, AscentState(b.h, b.v, b.m), b.t, r.burnout.t_r, 1e-14);
  const AscentState coarse = integrate(ode, AscentState(b.h, b.v, b.m), b.t, r.burnout.t_r, 1e-12);
  EXPECT_LT(rel(x[kVelocity], r.burnout.v_r), 1e-9);
  EXPECT_LT(rel(x[kAltitude], r.burnout.h_r), 1e-10);
  EXPECT_LT(rel(x[kMass], m.m_r), 1e-9);
  EXPECT_GT(rel(coarse[kVelocity], r.burnout.v_r) / rel(x[kVelocity], r.burnout.v_r), 30.0);
}

}  // namespace
}  // namespace apogee

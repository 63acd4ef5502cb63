// The Goddard problem for the paper's model (docs/theory/goddard.md): the optimal thrust program.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <vector>

#include <fmt/format.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include "apogee/core/error.hpp"
#include "apogee/core/scalar_search.hpp"
#include "apogee/paper/coast.hpp"
#include "apogee/paper/goddard.hpp"
#include "apogee/paper/optimum.hpp"

namespace apogee {
namespace {

constexpr double kVj = 1917.226;
constexpr double kK = 0.0374268;
constexpr double kG = 9.80665;
constexpr double kMr = 200.0;

PaperModel paper_model(double r, double K = kK) {
  return {r * kMr, kMr, kVj, K, kG};
}

// Flies a thrust law T(m, v) from (m_start, v_start, h = 0) down to m = m_r with RK4 in the
// mass (dv/dm = -(c/T)(T - K v^2 - m g)/m, dh/dm = -c v/T), so that all the propellant is burnt
// exactly, then coasts (Eqs. 14-16). Returns the apogee.
double fly_thrust_law(const PaperModel& model, double m_start, double v_start,
                      const std::function<double(double, double)>& thrust, int steps = 20000,
                      bool expect_rising = true) {
  const double c = model.v_j;
  const auto rhs = [&](double m, double v, double& dv, double& dh) {
    const double T = thrust(m, v);
    dv = -(c / T) * (T - model.K * v * v - m * model.g) / m;
    dh = -c * v / T;
  };
  const double dm = (model.m_r - m_start) / steps;
  double v = v_start;
  double h = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double m = m_start + i * dm;
    double a1, b1, a2, b2, a3, b3, a4, b4;
    rhs(m, v, a1, b1);
    rhs(m + 0.5 * dm, v + 0.5 * dm * a1, a2, b2);
    rhs(m + 0.5 * dm, v + 0.5 * dm * a2, a3, b3);
    rhs(m + dm, v + dm * a3, a4, b4);
    v += dm / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
    h += dm / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4);
    if (!expect_rising && !(v > 0.0)) {
      return 0.0;  // the rocket falls back: no apogee worth having
    }
  }
  EXPECT_GT(v, 0.0);
  return h + Coast(model.k_r(), model.g, v).height();
}

// Open-loop arc thrust as a function of the mass: T_s(v_s(m)).
double arc_thrust_at_mass(const PaperModel& model, double m) {
  return goddard_arc_thrust(model, goddard_surface_velocity(model, m));
}

TEST(GoddardSurface, ArcThrustKeepsTheStateOnTheSurface) {
  const PaperModel model = paper_model(4.0);
  const double c = model.v_j;
  for (double v : {50.0, 216.0, 370.0, 1000.0, 5000.0}) {
    const double m = goddard_surface_mass(model, v);
    const double T = goddard_arc_thrust(model, v);
    const double vdot = (T - model.K * v * v - m * model.g) / m;
    const double mdot = -T / c;
    // d/dt S(v, m) = g dm/dt - K v (2 + 3 v/c) dv/dt = 0 on the arc. Rounding only: the terms
    // of dS are of the order of g T / c and cancel (measured 7e-15 of it), v-dot is the same
    // formula rearranged (4.5e-16 of g) and the speed on the surface a TOMS 748 root to
    // 2^-49 = 1.8e-15 of it (core/roots.hpp; measured exact).
    const double dS = model.g * mdot - model.K * v * (2.0 + 3.0 * v / c) * vdot;
    EXPECT_NEAR(dS / (model.g * T / c), 0.0, 1e-13) << v;
    EXPECT_NEAR(vdot, goddard_arc_acceleration(model, v), 1e-14 * model.g) << v;
    EXPECT_LT(vdot, 0.0);
    EXPECT_NEAR(goddard_surface_velocity(model, m), v, 1e-14 * v);
  }
}

TEST(Goddard, ArcStaysOnSurface) {
  for (double r : {2.0, 4.0, 8.0}) {
    const PaperModel model = paper_model(r);
    const GoddardResult res = solve_goddard(model);
    ASSERT_EQ(res.structure, GoddardStructure::kImpulseArc);
    for (const GoddardSample& s : sample_goddard(model, res, 201, false)) {
      if (s.phase != GoddardPhase::kArc) {
        continue;
      }
      // The samples are the arc's closed forms: rounding (measured 1.8e-16 of m g).
      EXPECT_LT(std::abs(goddard_surface_residual(model, s.v, s.m)) / (s.m * model.g), 1e-14)
          << s.t;
    }
    // The impulse lands on the surface: v_0 = c ln(m_o / m_1), to rounding (measured 1.4e-15).
    EXPECT_NEAR(res.boost_end.v, kVj * std::log(model.m_o / res.boost_end.m),
                1e-13 * res.boost_end.v);
  }
}

// An independent quadrature: Boost's adaptive Gauss-Kronrod (61 points) to 1e-13, over [a, b]
// in either order.
template <class F>
double integral(F f, double a, double b) {
  using GK = boost::math::quadrature::gauss_kronrod<double, 61>;
  return a <= b ? GK::integrate(f, a, b, 15, 1e-13) : -GK::integrate(f, b, a, 15, 1e-13);
}

TEST(Goddard, PropellantUsedIsExact) {
  for (double r : {2.0, 4.0, 6.0, 8.0, 10.0}) {
    const PaperModel model = paper_model(r);
    const GoddardResult res = solve_goddard(model);
    ASSERT_TRUE(res.has_arc);
    const double m1 = res.boost_end.m;
    const double arc_end_mass = goddard_surface_mass(model, res.burnout.v_r);
    // The arc ends on the surface at m_r, and the masses add up: rounding (measured exact).
    EXPECT_NEAR(arc_end_mass, model.m_r, 1e-12 * model.m_r);
    EXPECT_NEAR(res.impulse_mass + (m1 - arc_end_mass), model.propellant_mass(),
                1e-12 * model.propellant_mass());
    // Independent check of T_s and of dt/dv: integral of T_s/c dt over the arc, in v. The
    // quadratures below are asked for 1e-13 (integral): allowed 1e-12 of the integral, measured
    // up to 4e-16.
    const auto flow_dv = [&](double v) {
      return goddard_arc_thrust(model, v) / kVj / -goddard_arc_acceleration(model, v);
    };
    const double burnt = integral(flow_dv, res.burnout.v_r, res.boost_end.v);
    EXPECT_NEAR(burnt, m1 - model.m_r, 1e-12 * model.propellant_mass());
    // The closed-form t(v) and h(v) against quadrature of dt/dv and v dt/dv.
    const auto dt_dv = [&](double v) { return 1.0 / -goddard_arc_acceleration(model, v); };
    const double t_r = integral(dt_dv, res.burnout.v_r, res.boost_end.v);
    const double h_r =
        integral([&](double v) { return v * dt_dv(v); }, res.burnout.v_r, res.boost_end.v);
    EXPECT_NEAR(res.burnout.t_r, t_r, 1e-12 * t_r);
    EXPECT_NEAR(res.burnout.h_r, h_r, 1e-12 * h_r);
  }
}

TEST(Goddard, ArcSatisfiesTheEquationOfMotion) {
  const PaperModel model = paper_model(6.0);
  const GoddardResult res = solve_goddard(model);
  const GoddardArc arc(model, res.boost_end.t, res.boost_end.v, res.boost_end.h);
  const double dt = 1e-3;
  for (int i = 1; i < 10; ++i) {
    const double t = res.burnout.t_r * i / 10.0;
    const double v_m = arc.velocity_at_time(t - dt), v_p = arc.velocity_at_time(t + dt);
    const double v = arc.velocity_at_time(t);
    const double m = arc.mass_at_velocity(v);
    const double dv_dt = (v_p - v_m) / (2 * dt);
    const double dm_dt = (arc.mass_at_velocity(v_p) - arc.mass_at_velocity(v_m)) / (2 * dt);
    const double dh_dt = (arc.altitude_at_velocity(v_p) - arc.altitude_at_velocity(v_m)) / (2 * dt);
    const double T = goddard_arc_thrust(model, v);
    // Central differences at dt = 1 ms: their truncation (dt^2 / 6 of the third derivative) and
    // rounding (a TOMS 748 root's 1.8e-15 of v over 2 dt) come to a few 1e-11 of the terms
    // (measured up to 4.4e-11): allowed 1e-9.
    EXPECT_NEAR(m * dv_dt, T - model.K * v * v - m * model.g, 1e-9 * T) << t;
    EXPECT_NEAR(-dm_dt * kVj, T, 1e-9 * T) << t;  // the mass flow is the thrust's
    EXPECT_NEAR(dh_dt, v, 1e-9 * v) << t;
  }
}

TEST(Goddard, BeatsConstantQAndConstantFlow) {
  const SolverSettings s;
  for (double r : {2.0, 4.0, 6.0, 8.0, 10.0}) {
    for (double cd : {0.2, 0.4}) {
      for (double d : {0.3, 0.5}) {
        const double K = drag_constant(cd, 1.225, d);
        const PaperModel model = paper_model(r, K);
        const double h_opt = solve_goddard(model).trajectory.apogee_m;
        const double h_q = optimize_constant_q(model, s).trajectory.apogee_m;
        const double h_f = optimize_constant_flow(model, s).trajectory.apogee_m;
        EXPECT_GT(h_opt, h_q) << fmt::format("r {} Cd {} d {}", r, cd, d);
        EXPECT_GT(h_opt, h_f) << fmt::format("r {} Cd {} d {}", r, cd, d);
        // Above the pure impulse (an admissible program), below the drag-free impulse.
        EXPECT_GT(h_opt, Coast(model.k_r(), kG, model.ideal_delta_v()).height());
        EXPECT_LT(h_opt, model.ideal_delta_v() * model.ideal_delta_v() / (2.0 * kG));
      }
    }
  }
}

// Boost to v_0 (1 + delta) instead of v_0, then reach the surface and follow it to m_r:
// delta > 0: the state is above the surface; coast (T = 0, mass m_1') until v = v_s(m_1').
// delta < 0: the state is below it; climb at constant speed (T = K v^2 + m g) until the mass is
// the surface mass at that speed. Both phases and the arc are in closed form. Returns the apogee.
double perturbed_boost_apogee(const PaperModel& model, double v0p) {
  const double c = model.v_j, g = model.g, K = model.K;
  const double m1p = model.m_o * std::exp(-v0p / c);
  double t = 0.0, h = 0.0, v = v0p, m = m1p;
  if (goddard_surface_residual(model, v0p, m1p) < 0.0) {
    const double k = K / m1p;
    v = goddard_surface_velocity(model, m1p);
    h = std::log((k * v0p * v0p + g) / (k * v * v + g)) / (2.0 * k);
    t = (std::atan(std::sqrt(k / g) * v0p) - std::atan(std::sqrt(k / g) * v)) / std::sqrt(g * k);
  } else {
    const double d_g = K * v0p * v0p / g;
    m = goddard_surface_mass(model, v0p);
    t = c / g * std::log((m1p + d_g) / (m + d_g));
    h = v0p * t;
  }
  EXPECT_GT(m, model.m_r);
  const GoddardArc arc(model, t, v, h);
  const double v_r = goddard_surface_velocity(model, model.m_r);
  return arc.altitude_at_velocity(v_r) + Coast(model.k_r(), g, v_r).height();
}

// A two-parameter family that contains the pure impulse and (nearly) constant thrust: an
// impulse to v_b, then constant thrust T until burnout. Its best member, found by nested
// NLopt searches, stays below the Goddard optimum.
TEST(Goddard, BeatsBestImpulsePlusConstantThrust) {
  for (double r : {4.0, 8.0}) {
    const PaperModel model = paper_model(r);
    const double h_opt = solve_goddard(model).trajectory.apogee_m;
    const double v_max = model.ideal_delta_v();
    double best_T = 0.0;
    const auto best_over_T = [&](double v_b) {
      const double m1 = model.m_o * std::exp(-v_b / kVj);
      const auto h_of_T = [&](double T) {
        return fly_thrust_law(
            model, m1, v_b, [T](double, double) { return T; }, 2000, false);
      };
      const ScalarOptimum o =
          maximize_bounded(h_of_T, 1.01 * m1 * kG, 200.0 * model.m_o * kG, 5.0 * m1 * kG);
      best_T = o.x;
      return o.f;
    };
    const ScalarOptimum outer = maximize_bounded(best_over_T, 1.0, 0.999 * v_max, 0.3 * v_max);
    best_over_T(outer.x);
    std::cout << fmt::format(
        "  r {}: best impulse {:.2f} m/s + constant thrust {:.1f} N: apogee {:.1f} m = {:.5f} of "
        "the optimum {:.1f} m\n",
        r, outer.x, best_T, outer.f, outer.f / h_opt, h_opt);
    EXPECT_LT(outer.f, h_opt);
    // The family is rich enough to come close: measured 0.980 of the optimum (r = 4), 0.947
    // (r = 8).
    EXPECT_GT(outer.f, 0.9 * h_opt);
  }
}

TEST(Goddard, PerturbedBoostLowersTheApogee) {
  for (double r : {2.0, 4.0, 6.0, 8.0, 10.0}) {
    const PaperModel model = paper_model(r);
    const GoddardResult res = solve_goddard(model);
    const double h_opt = res.trajectory.apogee_m;
    const double v0 = res.boost_end.v;
    // Unperturbed, the same closed forms by another path: rounding (measured 5.9e-16).
    EXPECT_NEAR(perturbed_boost_apogee(model, v0), h_opt, 1e-12 * h_opt);
    // The RK4 flight of the open-loop arc thrust T_s(v_s(m)) reproduces the closed form: at
    // 20000 steps in the mass its truncation is below the rounding of the steps' sum (measured
    // 4.6e-15).
    EXPECT_NEAR(fly_thrust_law(model, res.boost_end.m, v0,
                               [&](double m, double) { return arc_thrust_at_mass(model, m); }),
                h_opt, 1e-12 * h_opt);
    for (double delta : {-0.02, -0.005, 0.005, 0.02}) {
      EXPECT_LT(perturbed_boost_apogee(model, v0 * (1.0 + delta)), h_opt)
          << fmt::format("r {} delta {}", r, delta);
    }
  }
}

TEST(Goddard, ScaledOrShapedArcThrustLowersTheApogeeSlow) {
  for (double r : {2.0, 4.0, 8.0}) {
    const PaperModel model = paper_model(r);
    const GoddardResult res = solve_goddard(model);
    const double h_opt = res.trajectory.apogee_m;
    const double m1 = res.boost_end.m;
    // Mass flow scaled by (1 + eps) at each mass: all the propellant is still burnt.
    for (double eps : {-0.05, -0.01, 0.01, 0.05}) {
      const double h = fly_thrust_law(model, m1, res.boost_end.v, [&](double m, double) {
        return (1.0 + eps) * arc_thrust_at_mass(model, m);
      });
      EXPECT_LT(h, h_opt) << fmt::format("r {} eps {}", r, eps);
    }
    // Shaped perturbations (1 + eps sin(k pi s)), s the fraction of the arc propellant burnt.
    for (int k : {1, 2, 3}) {
      for (double eps : {-0.1, 0.1}) {
        const double h = fly_thrust_law(model, m1, res.boost_end.v, [&](double m, double) {
          const double s = (m1 - m) / (m1 - model.m_r);
          return (1.0 + eps * std::sin(k * M_PI * s)) * arc_thrust_at_mass(model, m);
        });
        EXPECT_LT(h, h_opt) << fmt::format("r {} k {} eps {}", r, k, eps);
      }
    }
  }
}

TEST(Goddard, TinyDragTendsToTheImpulse) {
  const PaperModel model0 = paper_model(4.0, 0.0);
  const double h_ideal = model0.ideal_delta_v() * model0.ideal_delta_v() / (2.0 * kG);
  const GoddardResult r0 = solve_goddard(model0);
  EXPECT_EQ(r0.structure, GoddardStructure::kImpulse);
  EXPECT_DOUBLE_EQ(r0.trajectory.apogee_m, h_ideal);
  double previous_gap = 0.0;
  for (double K : {1e-3, 1e-5, 1e-7, 1e-9}) {
    const PaperModel model = paper_model(4.0, K);
    const GoddardResult res = solve_goddard(model);
    const double h_imp = Coast(model.k_r(), kG, model.ideal_delta_v()).height();
    // At or above the pure impulse; below K* the optimum is that impulse (measured equal), so
    // the slack is rounding.
    EXPECT_GE(res.trajectory.apogee_m, h_imp * (1 - 1e-14));
    EXPECT_LT(res.trajectory.apogee_m, h_ideal);
    const double gap = std::abs(res.trajectory.apogee_m / h_ideal - 1.0);
    if (K < 1e-3) {
      EXPECT_LT(gap, previous_gap) << K;
    }
    previous_gap = gap;
  }
  // K = 1e-9 is a pure impulse: its coast loses 1 - ln(1 + x) / x < x / 2 = 1.80e-6 of the
  // drag-free height, x = k_r v_i^2 / g (Eq. 16; measured 1.80e-6).
  EXPECT_LT(previous_gap, 2e-6);
  // Below the threshold K* the optimum is a pure impulse; the apogee is continuous across K*.
  const PaperModel tiny = paper_model(4.0, 1e-9);
  EXPECT_EQ(solve_goddard(tiny).structure, GoddardStructure::kImpulse);
  const double v_i = model0.ideal_delta_v();
  const double K_star = model0.m_r * kG / (v_i * v_i * (1.0 + v_i / kVj));
  const GoddardResult below = solve_goddard(paper_model(4.0, K_star * (1 - 1e-7)));
  const GoddardResult above = solve_goddard(paper_model(4.0, K_star * (1 + 1e-7)));
  EXPECT_EQ(below.structure, GoddardStructure::kImpulse);
  EXPECT_EQ(above.structure, GoddardStructure::kImpulseArc);
  // K differs by 2e-7 of K* between the two; the impulse's apogee moves by d ln h / d ln K =
  // x / ((1 + x) ln(1 + x)) - 1 = -0.16 of that at K* (x = 1 / (1 + v_i / c)): 3.1e-8, measured
  // 3.1e-8. A jump at K* would be the arc's gain.
  EXPECT_NEAR(below.trajectory.apogee_m, above.trajectory.apogee_m,
              1e-7 * below.trajectory.apogee_m);
}

TEST(Goddard, BoundedThrust) {
  const PaperModel model = paper_model(4.0);
  const double h_unbounded = solve_goddard(model).trajectory.apogee_m;
  double previous = 0.0;
  for (double factor : {2.0, 5.0, 20.0, 100.0, 1000.0}) {
    const double T_max = factor * model.m_o * kG;
    const GoddardResult res = solve_goddard(model, T_max);
    ASSERT_EQ(res.structure, GoddardStructure::kFullThrustArc) << factor;
    const double h = res.trajectory.apogee_m;
    EXPECT_GT(h, previous) << factor;
    EXPECT_LT(h, h_unbounded) << factor;
    previous = h;
    // The boost ends on the surface, where the arc thrust is within the bound: its speed is
    // the surface's root at m_1 (TOMS 748, 1.8e-15 of v; the residual's slope in v is at most
    // 3 m g / v), so the residual is below 5.4e-15 of m g and rounding (measured 3.4e-16). The
    // mass is the full flow's over the boost: rounding (measured exact).
    EXPECT_LT(std::abs(goddard_surface_residual(model, res.boost_end.v, res.boost_end.m)),
              2e-14 * res.boost_end.m * kG);
    EXPECT_LE(res.arc_thrust_start, T_max);
    EXPECT_NEAR(res.boost_end.m, model.m_o - T_max / kVj * res.boost_end.t, 1e-9);
    // Full thrust throughout and arc-thrust perturbations do worse.
    EXPECT_GT(h, fly_thrust_law(model, model.m_o, 0.0, [&](double, double) { return T_max; }));
    for (double eps : {-0.05, 0.05}) {
      const double h_p =
          fly_thrust_law(model, res.boost_end.m, res.boost_end.v, [&](double m, double) {
            return std::min(T_max, (1.0 + eps) * arc_thrust_at_mass(model, m));
          });
      // Perturbed flight starts from the boost end: add the boost altitude.
      EXPECT_LT(h_p + res.boost_end.h, h) << fmt::format("T_max {} eps {}", T_max, eps);
    }
    // The sampled boost reaches the surface state.
    const std::vector<GoddardSample> samples = sample_goddard(model, res, 51);
    EXPECT_EQ(samples.front().phase, GoddardPhase::kBoost);
    EXPECT_DOUBLE_EQ(samples.back().h, h);
  }
  // The bounded optimum approaches the unbounded one as 1 / T_max: 6.6e-4 below it at 100
  // launch weights, 6.5e-5 at 1000 (measured).
  EXPECT_NEAR(previous, h_unbounded, 1e-4 * h_unbounded);
  // Full thrust throughout when the surface is never met: tiny drag.
  const PaperModel tiny = paper_model(4.0, 1e-9);
  const GoddardResult full = solve_goddard(tiny, 10.0 * tiny.m_o * kG);
  EXPECT_EQ(full.structure, GoddardStructure::kFullThrust);
  EXPECT_FALSE(full.has_arc);
  EXPECT_NEAR(full.burnout.t_r, tiny.propellant_mass() * kVj / (10.0 * tiny.m_o * kG),
              1e-12);  // the same formula: rounding (measured exact)
  EXPECT_THROW(solve_goddard(model, 0.9 * model.m_o * kG), PhysicsError);
}

TEST(Goddard, SampledProgramIsConsistent) {
  const PaperModel model = paper_model(4.0);
  const GoddardResult res = solve_goddard(model);
  const std::vector<GoddardSample> s = sample_goddard(model, res, 101);
  ASSERT_EQ(s.front().phase, GoddardPhase::kImpulse);
  EXPECT_DOUBLE_EQ(s.front().m, model.m_o);
  EXPECT_DOUBLE_EQ(s.front().impulse_mass, res.impulse_mass);
  double burnt = res.impulse_mass;
  for (std::size_t i = 1; i < s.size(); ++i) {
    EXPECT_GE(s[i].t, s[i - 1].t);
    EXPECT_LE(s[i].m, s[i - 1].m);
    if (s[i].phase == GoddardPhase::kArc && s[i - 1].phase == GoddardPhase::kArc) {
      burnt += 0.5 * (s[i].mass_flow + s[i - 1].mass_flow) * (s[i].t - s[i - 1].t);
    }
  }
  // The trapezoid rule over the 101 samples (second order): measured 7.1e-6 of the propellant.
  EXPECT_NEAR(burnt, model.propellant_mass(), 2e-5 * model.propellant_mass());
  EXPECT_DOUBLE_EQ(s.back().h, res.trajectory.apogee_m);
  EXPECT_DOUBLE_EQ(s.back().t, res.trajectory.apogee_time_s());
  EXPECT_EQ(s.back().v, 0.0);
}

TEST(Goddard, PaperCaseNumbers) {
  const SolverSettings settings;
  std::cout << "  r    v_0 (m/s)  m_1 (kg)  t_r (s)  v_r (m/s)  h_r (m)   apogee (m)  "
               "const-q (m)  q/opt    const-mdot (m)  mdot/opt\n";
  for (double r : {4.0, 6.0, 8.0}) {
    const PaperModel model = paper_model(r);
    const GoddardResult res = solve_goddard(model);
    const double h = res.trajectory.apogee_m;
    const double h_q = optimize_constant_q(model, settings).trajectory.apogee_m;
    const double h_f = optimize_constant_flow(model, settings).trajectory.apogee_m;
    std::cout << fmt::format(
        "  {:<3} {:9.3f}  {:8.3f}  {:7.3f}  {:9.3f}  {:8.1f}  {:10.1f}  {:11.1f}  {:.5f}  {:14.1f} "
        " "
        "{:.5f}\n",
        r, res.boost_end.v, res.boost_end.m, res.burnout.t_r, res.burnout.v_r, res.burnout.h_r, h,
        h_q, h_q / h, h_f, h_f / h);
    EXPECT_LT(h_q, h);
    EXPECT_LT(h_f, h);
  }
}

}  // namespace
}  // namespace apogee

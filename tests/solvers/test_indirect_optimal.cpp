// The optimal program from the necessary conditions (src/solvers/indirect_optimal.cpp) against
// independent references: the closed-form semi-analytic optimum of the paper's model
// (solve_goddard, docs/theory/goddard.md), the COPS benchmark's published optimum, and the direct
// method on the same dynamics.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "apogee/models/drag.hpp"
#include "apogee/paper/goddard.hpp"
#include "apogee/solvers/direct_optimal.hpp"
#include "apogee/solvers/indirect_optimal.hpp"
#include "support/paper_case.hpp"

namespace apogee {
namespace {

using testing_support::paper_model;

TEST(IndirectOptimal, PaperModelMatchesTheClosedForm) {
  for (double r : {4.0, 6.0, 8.0}) {
    const PaperModel m = paper_model(r);
    const GoddardResult exact = solve_goddard(m);
    const IndirectResult ind = solve_indirect(paper_direct_problem(m));
    EXPECT_EQ(ind.structure, "impulse_arc_coast");
    EXPECT_NEAR(ind.impulse_mass, exact.impulse_mass, 1e-9 * m.m_o);
    EXPECT_NEAR(ind.flight.burnout_velocity_m_s, exact.burnout.v_r, 1e-7 * exact.burnout.v_r);
    EXPECT_NEAR(ind.flight.apogee_m, exact.trajectory.apogee_m, 1e-9 * exact.trajectory.apogee_m)
        << "r = " << r;
    EXPECT_NEAR(ind.flight.burn_time_s, exact.burnout.t_r, 1e-8 * exact.burnout.t_r);
  }
}

TEST(IndirectOptimal, BoundedPaperModelMatchesTheClosedForm) {
  for (double bound : {2.0, 5.0, 10.0}) {
    const PaperModel m = paper_model(6.0);
    const double t_max = bound * m.m_o * m.g;
    const GoddardResult exact = solve_goddard(m, t_max);
    const IndirectResult ind = solve_indirect(paper_direct_problem(m, t_max));
    EXPECT_EQ(ind.structure, "full_thrust_arc_coast");
    EXPECT_NEAR(ind.boost_end_time, exact.boost_end.t, 1e-8 * exact.boost_end.t);
    EXPECT_NEAR(ind.flight.apogee_m, exact.trajectory.apogee_m, 1e-9 * exact.trajectory.apogee_m)
        << "bound " << bound;
  }
}

TEST(IndirectOptimal, CopsBenchmark) {
  const IndirectResult ind = solve_indirect(cops_goddard_problem());
  EXPECT_EQ(ind.structure, "full_thrust_arc_coast");
  EXPECT_NEAR(ind.flight.apogee_m, 1.01283, 1e-5);
  EXPECT_NEAR(ind.flight.apogee_m, 1.0128369, 5e-7);
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

// A smooth synthetic model with every dependence the general surface has: drag
// k0 exp(-h/H) v^2, inverse-square gravity and an exhaust velocity that rises with altitude as a
// nozzle's does (c0 + dc (1 - exp(-h/Hc))), with its partials in closed form.
constexpr double kK0 = 0.04, kH = 7000.0, kR = 6.371e6, kG0 = 9.80665;
constexpr double kC0 = 1800.0, kDc = 150.0, kHc = 8000.0;
AscentDynamics synthetic_dynamics() {
  AscentDynamics d;
  d.drag = [](double h, double v) { return kK0 * std::exp(-h / kH) * v * std::abs(v); };
  d.gravity = [](double h) { return kG0 * std::pow(kR / (kR + h), 2); };
  d.exhaust_velocity = [](double h) { return kC0 + kDc * (1.0 - std::exp(-h / kHc)); };
  return d;
}
DynamicsPartials synthetic_partials(double h, double v) {
  DynamicsPartials p;
  const double k = kK0 * std::exp(-h / kH);
  p.D = k * v * v;
  p.D_h = -p.D / kH;
  p.D_v = 2.0 * k * v;
  p.D_hv = -p.D_v / kH;
  p.D_vv = 2.0 * k;
  p.g = kG0 * std::pow(kR / (kR + h), 2);
  p.g_h = -2.0 * p.g / (kR + h);
  const double e = std::exp(-h / kHc);
  p.c = kC0 + kDc * (1.0 - e);
  p.c_h = kDc * e / kHc;
  p.c_hh = -kDc * e / (kHc * kHc);
  return p;
}
DirectProblem synthetic_problem(std::optional<double> max_mass_flow = {}) {
  DirectProblem p;
  p.dynamics = synthetic_dynamics();
  p.m_o = 800.0;
  p.m_r = 200.0;
  p.max_mass_flow = max_mass_flow;
  return p;
}

TEST(IndirectOptimal, PartialsByDifferencesMatchTheClosedForms) {
  // Central differences (steps of IndirectSettings: 1e-5 c^2/g, 1e-3 c) against the closed
  // forms: truncation (dh/H)^2 / 6 ~ 6e-7 for the h-derivatives, exact in v for a quadratic drag.
  const double c = kC0, g = kG0;
  const double dh = 1e-5 * c * c / g, dv = 1e-3 * c;
  for (double h : {0.0, 12000.0, 40000.0}) {
    for (double v : {300.0, 1500.0}) {
      const DynamicsPartials a = partials_by_differences(synthetic_dynamics(), h, v, dh, dv);
      const DynamicsPartials e = synthetic_partials(h, v);
      for (auto [x, y] :
           {std::pair{a.D, e.D}, {a.D_v, e.D_v}, {a.D_vv, e.D_vv}, {a.g, e.g}, {a.c, e.c}}) {
        EXPECT_NEAR(x, y, 1e-10 * std::abs(y));
      }
      for (auto [x, y] : {std::pair{a.D_h, e.D_h},
                          {a.D_hv, e.D_hv},
                          {a.g_h, e.g_h},
                          {a.c_h, e.c_h},
                          {a.c_hh, e.c_hh}}) {
        EXPECT_NEAR(x, y, 2e-6 * std::abs(y)) << "h " << h << " v " << v;
      }
    }
  }
}

TEST(IndirectOptimal, SurfaceGradientIsTheDerivativeOfTheSurface) {
  // S_h, S_v, S_m of Eq. G1 against central differences of S itself (closed-form partials).
  auto S = [](double h, double v, double m) {
    return singular_surface(synthetic_partials(h, v), v, m).S;
  };
  for (double h : {0.0, 20000.0}) {
    for (double v : {400.0, 1200.0}) {
      const double m = 500.0;
      const SurfacePoint s = singular_surface(synthetic_partials(h, v), v, m);
      const double dh = 1.0, dv = 1e-3, dm = 1e-3;
      const double scale = m * kG0;  // the size of S's terms
      EXPECT_NEAR(s.S_h, (S(h + dh, v, m) - S(h - dh, v, m)) / (2 * dh), 1e-9 * scale);
      EXPECT_NEAR(s.S_v, (S(h, v + dv, m) - S(h, v - dv, m)) / (2 * dv), 1e-8 * scale);
      EXPECT_NEAR(s.S_m, (S(h, v, m + dm) - S(h, v, m - dm)) / (2 * dm), 1e-9 * kG0);
    }
  }
}

TEST(IndirectOptimal, ArcMassFlowHoldsTheSurface) {
  // dS/dt = S_h v + S_v (u c - D - m g)/m - S_m u vanishes at the flow of Eq. G2 (tau = 0).
  const double h = 15000.0, v = 800.0, m = 450.0;
  const DynamicsPartials p = synthetic_partials(h, v);
  const SurfacePoint s = singular_surface(p, v, m);
  const double u = singular_mass_flow(p, s, v, m, 0.0);
  const double dSdt = s.S_h * v + s.S_v * (u * p.c - p.D - m * p.g) / m - s.S_m * u;
  EXPECT_NEAR(dSdt, 0.0, 1e-12 * std::abs(s.S_v * p.c * u / m));
  // With relaxation: dS/dt = -S / tau.
  const double tau = 2.0;
  const double u2 = singular_mass_flow(p, s, v, m, tau);
  EXPECT_NEAR(s.S_h * v + s.S_v * (u2 * p.c - p.D - m * p.g) / m - s.S_m * u2, -s.S / tau,
              1e-12 * std::abs(s.S_v * p.c * u / m));
}

TEST(IndirectOptimal, ConditionsHoldWithAnAltitudeDependentExhaustVelocity) {
  // The costates integrated along the solution keep the switching function at 0 on the arc
  // only if the surface has the c(h) terms right (docs/theory/goddard.md, Eq. G1: -m v^2 c_h / c);
  // dropping them moves the surface by ~m v^2 c_h / c ~ 1e-2 of m g, which the switching
  // function would show at that order.
  const IndirectResult r = solve_indirect(synthetic_problem());
  EXPECT_EQ(r.structure, "impulse_arc_coast");
  EXPECT_TRUE(r.checks.satisfied) << r.checks.failure;
  EXPECT_LT(r.checks.max_arc_switching, 1e-6);
  EXPECT_LT(r.checks.max_surface_residual, 1e-7);
  EXPECT_LT(r.checks.max_coast_switching, 1e-6);
  EXPECT_LT(r.checks.max_hamiltonian, 1e-5);
  EXPECT_GT(r.checks.min_legendre_clebsch, 0.0);
}

TEST(IndirectOptimal, AgreesWithTheDirectMethodOnTheSyntheticModelSlow) {
  // The direct method (16 or 24 segments) is a restriction of the continuous problem: below the
  // indirect optimum by its discretisation gap (docs/theory/goddard.md: order 4 in N, ~1e-7 at N =
  // 16) up to its integration error; never above it by more than that error. Tolerance below: 1e-9
  // of the apogee, the size of both flights' integration errors (the indirect at rtol 1e-10 moves
  // by ~2e-9 at rtol 1e-13; the direct's RK4 alike).
  const double launch_weight_flow = 800.0 * kG0 / kC0;
  for (std::optional<double> bound :
       {std::optional<double>{}, std::optional<double>{3.0 * launch_weight_flow},
        std::optional<double>{5.0 * launch_weight_flow}}) {
    const DirectProblem p = synthetic_problem(bound);
    const IndirectResult ind = solve_indirect(p);
    EXPECT_TRUE(ind.checks.satisfied) << ind.checks.failure;
    // Four phases (full thrust, arc, full thrust, coast) need more segments than two or three
    // for the same gap: 24 (measured: 8e-7 of the apogee; 2.6e-6 at 16).
    DirectSettings ds;
    ds.segments = ind.structure == "full_thrust_arc_full_thrust_coast" ? 24 : 16;
    const DirectResult d = solve_direct(p, ds);
    const double gap = ind.flight.apogee_m - d.flight.apogee_m;
    EXPECT_GT(gap, -1e-9 * ind.flight.apogee_m) << ind.structure;
    EXPECT_LT(gap, 1e-6 * ind.flight.apogee_m) << ind.structure;
  }
}

TEST(IndirectOptimal, TinyDragIsAPureImpulse) {
  // Below K* (docs/theory/goddard.md) the propellant is gone before the surface is reached: one
  // impulse to c ln r, then the coast; with K -> 0 the apogee tends to (c ln r)^2 / (2 g).
  PaperModel m = paper_model(4.0);
  m.K = 1e-7;
  const IndirectResult r = solve_indirect(paper_direct_problem(m));
  EXPECT_EQ(r.structure, "impulse_coast");
  EXPECT_NEAR(r.impulse_mass, m.m_o - m.m_r, 1e-12 * m.m_o);
  const double v_i = m.v_j * std::log(m.m_o / m.m_r);
  EXPECT_NEAR(r.flight.burnout_velocity_m_s, v_i, 1e-12 * v_i);
  EXPECT_NEAR(r.flight.apogee_m, solve_goddard(m).trajectory.apogee_m, 1e-9 * r.flight.apogee_m);
  EXPECT_TRUE(r.checks.satisfied) << r.checks.failure;
}

TEST(IndirectOptimal, TightBoundIsFullThrustThroughout) {
  // Little drag and a bound: the surface is never reached, full thrust to burnout, as the
  // semi-analytic solution finds (docs/theory/goddard.md: "tiny drag gives full thrust
  // throughout").
  PaperModel m = paper_model(4.0);
  m.K = 1e-6;
  const double t_max = 2.0 * m.m_o * m.g;
  const IndirectResult r = solve_indirect(paper_direct_problem(m, t_max));
  EXPECT_EQ(r.structure, "full_thrust_coast");
  EXPECT_NEAR(r.flight.burn_time_s, (m.m_o - m.m_r) * m.v_j / t_max, 1e-9 * r.flight.burn_time_s);
  const GoddardResult exact = solve_goddard(m, t_max);
  EXPECT_NEAR(r.flight.apogee_m, exact.trajectory.apogee_m, 1e-9 * r.flight.apogee_m);
  EXPECT_TRUE(r.checks.satisfied) << r.checks.failure;
}

TEST(IndirectOptimal, BoundCuttingTheArcShortExitsWhereTheSwitchingFunctionReturnsToZero) {
  // When the arc's flow would exceed the bound before burnout, the arc ends earlier and full
  // flow follows to burnout; the exit is where the switching function is 0 at burnout, and it
  // beats exiting later (where the bound is reached) or earlier.
  const DirectProblem p = synthetic_problem(3.0 * 800.0 * kG0 / kC0);
  const IndirectResult r = solve_indirect(p);
  ASSERT_EQ(r.structure, "full_thrust_arc_full_thrust_coast") << r.structure;
  ASSERT_TRUE(r.arc_exit_time.has_value());
  EXPECT_TRUE(r.checks.satisfied) << r.checks.failure;
  for (double shift : {-0.5, -0.05, 0.05, 0.5}) {
    IndirectSettings s;
    s.arc_exit_time = *r.arc_exit_time + shift;
    s.check = false;
    EXPECT_LT(solve_indirect(p, s).flight.apogee_m, r.flight.apogee_m) << shift;
  }
  // A negative control for the checks: leaving the surface at once (full thrust throughout, an
  // extremal only if the switching function stayed >= 0) is detected as violating them.
  IndirectSettings s;
  s.arc_exit_time = r.boost_end_time;
  const IndirectResult wrong = solve_indirect(p, s);
  EXPECT_EQ(wrong.structure, "full_thrust_coast");
  EXPECT_FALSE(wrong.checks.satisfied);
  EXPECT_LT(wrong.flight.apogee_m, r.flight.apogee_m);
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

// The synthetic model with a drag factor of a Cd(Mach) table at a constant speed of sound of
// 300 m/s: flat to Mach 2, rising by 0.5 per Mach above it (a forward kink at Mach 2, v = 600
// m/s), so that the arc reaches the kink from below and holds it.
constexpr double kSound = 300.0;
DirectProblem kinked_problem() {
  DirectProblem p = synthetic_problem();
  const auto table = std::make_shared<MachTableDragCoefficient>(std::vector<double>{0.0, 2.0, 6.0},
                                                                std::vector<double>{1.0, 1.0, 3.0});
  p.dynamics.drag = [table](double h, double v) {
    return kK0 * std::exp(-h / kH) * table->at(std::abs(v) / kSound) * v * std::abs(v);
  };
  p.dynamics.kink_mach = table->kinks();
  p.dynamics.speed_of_sound = [](double) { return kSound; };
  return p;
}

TEST(IndirectOptimal, AMachHoldFliesTheThrustThatHoldsTheSpeed) {
  // On the hold M = 2 at a constant speed of sound, v = 600 m/s and dv/dt = 0: the thrust is
  // D + m g exactly (Eq. G5 with a_h = 0), the closed form the samples are checked against. The
  // direct method (24 segments, warm-started next to the program) knows nothing of kinks: it
  // must lie below the indirect optimum by at most its gap (measured 1.5e-6 of the apogee), never
  // above it by more than the integration errors (1e-9).
  const DirectProblem p = kinked_problem();
  ASSERT_EQ(p.dynamics.kink_mach, (std::vector<double>{2.0, 6.0}));
  std::vector<IndirectSample> samples;
  const IndirectResult r = solve_indirect(p, {}, &samples);
  ASSERT_TRUE(r.checks.satisfied) << r.checks.failure;
  EXPECT_EQ(r.structure, "impulse_arc_mach_hold_arc_coast");
  int on_hold = 0;
  for (const IndirectSample& s : samples) {
    if (s.phase != GoddardPhase::kMachHold)
      continue;
    ++on_hold;
    EXPECT_NEAR(s.v, 2.0 * kSound, 1e-8 * s.v);
    const double thrust = p.dynamics.drag(s.h, s.v) + s.m * p.dynamics.gravity(s.h);
    EXPECT_NEAR(s.thrust, thrust, 1e-6 * thrust) << s.t;
  }
  EXPECT_GT(on_hold, 5);
  DirectSettings ds;
  ds.segments = 24;
  const DirectResult d = solve_direct(p, ds, indirect_warm_start(p, {}, r, ds.segments));
  const double gap = r.flight.apogee_m - d.flight.apogee_m;
  EXPECT_GT(gap, -1e-9 * r.flight.apogee_m);
  EXPECT_LT(gap, 1e-5 * r.flight.apogee_m);
}

}  // namespace
}  // namespace apogee

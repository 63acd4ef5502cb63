// The direct method for the Goddard problem (docs/theory/goddard.md, "Direct method") and its
// validation against the published COPS benchmark.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/paper/coast.hpp"
#include "apogee/paper/goddard.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/direct_optimal.hpp"

namespace apogee {
namespace {

constexpr double kVj = 1917.226;
constexpr double kK = 0.0374268;
constexpr double kG = 9.80665;
constexpr double kMr = 200.0;

PaperModel paper_model(double r) {
  return {r * kMr, kMr, kVj, kK, kG};
}

DirectSettings with_segments(int n) {
  DirectSettings s;
  s.segments = n;
  return s;
}

// The same program flown with 8 times the steps: the integration error of `f`.
double integration_error(const DirectProblem& p, const DirectResult& r, const DirectSettings& s) {
  DirectSettings fine = s;
  fine.min_burn_steps *= 8;
  fine.steps_per_segment *= 8;
  fine.coast_steps *= 8;
  return r.flight.apogee_m - fly_program(p, r.program, fine).apogee_m;
}

TEST(DirectFlight, CoastMatchesTheClosedForm) {
  const PaperModel model = paper_model(4.0);
  const DirectProblem p = paper_direct_problem(model);
  // A nearly instantaneous burn of everything, then the coast (RK4 in v vs Eqs. 14-16).
  const std::vector<DirectSegment> prog{{1e-7, (model.m_o - model.m_r) / 1e-7}};
  const DirectFlight f = fly_program(p, prog);
  const Coast coast(model.k_r(), model.g, f.burnout_velocity_m_s);
  // The burn loses to drag and g over its 1e-7 s: measured 2.1e-5 m/s (below the drag at
  // burnout over the whole burn, K v^2 / m_r x 1e-7 s = 1.3e-4 m/s).
  EXPECT_NEAR(f.burnout_velocity_m_s, model.v_j * std::log(4.0), 1e-4);
  // The coast's RK4 in v (coast_steps): measured 6.0e-10 of the height, 1.9e-14 of the time.
  EXPECT_NEAR(f.apogee_m - f.burnout_altitude_m, coast.height(), 1e-9 * coast.height());
  EXPECT_NEAR(f.coast_time_s, coast.time_to_apogee(), 1e-12 * coast.time_to_apogee());
  EXPECT_NEAR(f.propellant_kg, model.m_o - model.m_r, 1e-9);  // rounding (measured exact)
}

TEST(DirectFlight, ConstantFlowMatchesTheImplicitScheme) {
  // One segment of constant flow: RK4 vs the paper's implicit scheme, Richardson-extrapolated.
  const PaperModel model = paper_model(6.0);
  const double mdot = 8.5887;
  const double t_b = (model.m_o - model.m_r) / mdot;
  const DirectFlight f = fly_program(paper_direct_problem(model), {{t_b, mdot}});
  const double h400 = constant_flow_implicit_trajectory(model, mdot, 400).apogee_m;
  const double h800 = constant_flow_implicit_trajectory(model, mdot, 800).apogee_m;
  const double extrapolated = (4.0 * h800 - h400) / 3.0;
  // RK4 at the default steps and the second-order scheme extrapolated from N = 400 and 800
  // agree to 2.0e-7 m (measured, 4.5e-12 of the apogee).
  EXPECT_NEAR(f.apogee_m, extrapolated, 1e-6);
  EXPECT_NEAR(f.burn_time_s, t_b, 1e-12 * t_b);
}

TEST(DirectFlight, WarmStartTendsToTheSemiAnalyticOptimum) {
  // The semi-analytic program sampled on ever finer segments flies ever closer to its apogee.
  const PaperModel model = paper_model(4.0);
  const DirectProblem p = paper_direct_problem(model);
  const GoddardResult opt = solve_goddard(model);
  double prev_gap = 1e300;
  for (int n : {8, 32, 128}) {
    const std::vector<DirectSegment> prog = goddard_warm_start(model, opt, n);
    const DirectFlight f = fly_program(p, prog);
    // The segments' masses add up to the propellant: rounding of up to 128 terms (measured
    // 3.8e-16 of m_o).
    EXPECT_NEAR(f.propellant_kg, model.m_o - model.m_r, 1e-13 * model.m_o);
    const double gap = std::abs(opt.trajectory.apogee_m - f.apogee_m);
    EXPECT_LT(gap, prev_gap) << n;
    prev_gap = gap;
  }
  // The gap tends to what the impulse, flown as a segment of 1e-4 t_r (goddard_warm_start),
  // loses to drag and g: measured 1.008 m at N = 32, 1.004 m at 128.
  EXPECT_LT(prev_gap, 1.2);
  EXPECT_THROW(goddard_warm_start(model, opt, 0), std::invalid_argument);
}

// docs/theory/goddard.md, "Direct method": on the paper's model the direct optimum rises towards
// the semi-analytic one as N doubles, with an observed order of about 4, and never exceeds it by
// more than the integration error.
TEST(DirectOptimal, ConvergesToTheSemiAnalyticOptimumSlow) {
  for (double r : {4.0, 8.0}) {
    const PaperModel model = paper_model(r);
    const DirectProblem p = paper_direct_problem(model);
    const double exact = solve_goddard(model).trajectory.apogee_m;
    double prev_apogee = 0.0, prev_gap = 0.0;
    for (int n : {2, 4, 8, 16, 32}) {
      const DirectSettings s = with_segments(n);
      const DirectResult res = solve_direct(p, s);
      EXPECT_TRUE(res.converged()) << res.status;
      const double err = std::abs(integration_error(p, res, s));
      const double gap = exact - res.flight.apogee_m;
      std::cout << fmt::format("r {} N {:2d}: apogee {:.6f} m, gap {:.3e} m, order {:.2f}\n", r, n,
                               res.flight.apogee_m, gap,
                               prev_gap > 0 ? std::log2(prev_gap / gap) : 0.0);
      EXPECT_LT(err, 1e-4) << n;  // measured up to 3.7e-5 m
      EXPECT_NEAR(res.flight.propellant_kg, model.m_o - model.m_r, 1e-13 * model.m_o);
      EXPECT_GE(res.flight.apogee_m, res.warm_start_apogee_m);
      EXPECT_GT(res.flight.apogee_m, prev_apogee) << n;  // rises with N
      EXPECT_GT(gap, -err - 1e-6) << n;                  // never above the true optimum
      if (n >= 8) {
        EXPECT_GT(std::log2(prev_gap / gap), 3.5) << n;  // observed order ~4 (4.2-5.0)
      }
      prev_apogee = res.flight.apogee_m;
      prev_gap = gap;
    }
    EXPECT_LT(prev_gap / exact, 5e-7);  // N = 32: 6.9e-8 (r = 4), 2.8e-7 (r = 8)
  }
}

TEST(DirectOptimal, BoundedThrustMatchesTheSemiAnalyticOptimumSlow) {
  const PaperModel model = paper_model(6.0);
  const double t_max = 5.0 * model.m_o * model.g;
  const GoddardResult exact = solve_goddard(model, t_max);
  const DirectResult res = solve_direct(paper_direct_problem(model, t_max), with_segments(16));
  EXPECT_TRUE(res.converged()) << res.status;
  for (const DirectSegment& s : res.program) {
    EXPECT_LE(s.mass_flow_kg_s * model.v_j, t_max * (1.0 + 1e-9));
  }
  const double gap = exact.trajectory.apogee_m - res.flight.apogee_m;
  EXPECT_GT(gap, -1e-4);  // the integration error allowed above (measured up to 3.7e-5 m)
  EXPECT_LT(gap, 0.5);    // the discretisation gap at N = 16: measured 0.152 m
}

TEST(DirectOptimal, RejectsInvalidProblems) {
  DirectProblem p = paper_direct_problem(paper_model(4.0), 0.5 * 800 * kG);
  EXPECT_THROW(solve_direct(p), PhysicsError);  // cannot lift off
  p = paper_direct_problem(paper_model(4.0));
  p.m_r = p.m_o;
  EXPECT_THROW(solve_direct(p), PhysicsError);
  p = paper_direct_problem(paper_model(4.0));
  p.dynamics.gravity = nullptr;
  EXPECT_THROW(solve_direct(p), std::invalid_argument);
}

// The published benchmark: COPS 3.0 problem 10 (Dolan, More, Munson 2004; Bryson 1999), the
// Goddard rocket in normalised units, final altitude 1.01283 (COPS, 6 figures). The continuous
// optimum lies a few 1e-6 above COPS's trapezoidal discretisations (nh = 100: 1.0128319,
// nh = 400: 1.0128363), so the tolerance is 1e-5: the published rounding (5e-6) plus the
// discretisation spread of the published solutions. This run: 1.0128369, flat in N to 3e-9.
TEST(DirectOptimal, CopsGoddardBenchmarkSlow) {
  const DirectProblem p = cops_goddard_problem();
  const PaperModel launch = launch_paper_model(p);
  EXPECT_DOUBLE_EQ(launch.K, 310.0);
  EXPECT_DOUBLE_EQ(launch.v_j, 0.5);
  EXPECT_DOUBLE_EQ(*p.max_mass_flow * 0.5, 3.5);
  double h16 = 0.0;
  for (int n : {8, 16}) {
    const DirectSettings s = with_segments(n);
    const DirectResult r = solve_direct(p, s);
    EXPECT_TRUE(r.converged()) << r.status;
    EXPECT_NEAR(r.flight.apogee_m, 1.01283, 1e-5) << n;
    EXPECT_LT(std::abs(integration_error(p, r, s)), 1e-10);  // measured 6.8e-12
    EXPECT_NEAR(r.flight.propellant_kg, 0.4, 1e-12);         // rounding (measured 1.1e-16)
    EXPECT_GT(r.flight.apogee_m, r.warm_start_apogee_m);
    for (const DirectSegment& seg : r.program) {
      EXPECT_LE(seg.mass_flow_kg_s * 0.5, 3.5 * (1.0 + 1e-9));
    }
    // The program starts at full thrust (bang), as the singular-arc structure says: on the
    // bound, to rounding (measured 4.4e-15; allowed as the bound's check above).
    EXPECT_NEAR(r.program.front().mass_flow_kg_s * 0.5, 3.5, 3.5e-9);
    std::cout << fmt::format("COPS Goddard N {:2d}: h_f {:.9f}, burn time {:.6f}, {}\n", n,
                             r.flight.apogee_m, r.flight.burn_time_s, r.status);
    h16 = r.flight.apogee_m;
  }
  // This implementation's converged value, printed to 7 decimals (half a unit: 5e-8); measured
  // 1.5e-8 from it.
  EXPECT_NEAR(h16, 1.0128369, 1e-7);
}

// Perturbing the direct optimum of the benchmark (altitude-dependent drag and gravity) lowers
// h_f: shift the switch from full thrust, scale the arc flows (all propellant still burnt:
// durations rescaled).
TEST(DirectOptimal, PerturbedBenchmarkProgramIsWorseSlow) {
  const DirectProblem p = cops_goddard_problem();
  const DirectResult r = solve_direct(p, with_segments(8));
  const double best = r.flight.apogee_m;
  for (double shift : {-0.02, -0.002, 0.002, 0.02}) {
    // The switch from full thrust moved by `shift` of the boost time, the propellant taken
    // from (or given to) the next segment at its flow.
    std::vector<DirectSegment> prog = r.program;
    const double dt = shift * prog[0].duration_s;
    prog[0].duration_s += dt;
    prog[1].duration_s -= dt * prog[0].mass_flow_kg_s / prog[1].mass_flow_kg_s;
    ASSERT_GT(prog[1].duration_s, 0.0);
    EXPECT_LT(fly_program(p, prog).apogee_m, best) << shift;
  }
  for (double scale : {0.95, 0.99, 1.01, 1.05}) {
    std::vector<DirectSegment> prog = r.program;
    for (std::size_t i = 1; i < prog.size(); ++i) {
      prog[i].mass_flow_kg_s *= scale;
      prog[i].duration_s /= scale;
    }
    EXPECT_LT(fly_program(p, prog).apogee_m, best) << scale;
  }
}

}  // namespace
}  // namespace apogee

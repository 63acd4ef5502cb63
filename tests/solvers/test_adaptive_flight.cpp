// The adaptive integrator (Boost.Odeint Dormand-Prince 5(4), src/solvers/adaptive_flight.cpp)
// against the paper's solutions on the paper's model, its convergence as the tolerance is
// tightened, its failures, and a flight above the standard atmosphere's top.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apogee/case/case_solver.hpp"
#include "apogee/case/general_optimum.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/adaptive_flight.hpp"

namespace apogee {
namespace {

AdaptiveSettings tol(double rtol, double atol) {
  AdaptiveSettings s;
  s.rtol = rtol;
  s.atol = atol;
  return s;
}

CaseSpec paper_case(double r) {
  return Spec::paper_default({fmt::format("vehicle.mass_ratio={}", r)}).at(0).spec;
}

TEST(AdaptiveFlight, AgreesWithRichardsonExtrapolatedImplicitSchemeOnThePaperModel) {
  // Constant flow at the paper's optima (mass ratios 4, 6, 8): the implicit scheme of Eq. 17
  // Richardson-extrapolated from N = 2000 and 1000 (error ~1e-6 m) against the adaptive
  // integrator at rtol 1e-11: agreement within 1e-4 m; and N = 100 / 50 extrapolated (the
  // paper's resolution) within 0.05 m.
  const double flows[] = {6.1827, 8.5887, 11.0165};
  const double ratios[] = {4, 6, 8};
  for (int i = 0; i < 3; ++i) {
    const CaseSpec c = paper_case(ratios[i]);
    const PaperModel m = c.paper_model();
    auto extrapolated = [&](int N) {
      const double fine = constant_flow_implicit_trajectory(m, flows[i], N).apogee_m;
      const double coarse = constant_flow_implicit_trajectory(m, flows[i], N / 2).apogee_m;
      return (4.0 * fine - coarse) / 3.0;
    };
    const Trajectory a =
        fly_adaptive(flight_model(c), BurnProgram::kConstantFlow, flows[i], tol(1e-11, 1e-9));
    EXPECT_NEAR(a.apogee_m, extrapolated(2000), 1e-4) << "r = " << ratios[i];
    EXPECT_NEAR(a.apogee_m, extrapolated(100), 0.05) << "r = " << ratios[i];
    const Trajectory imp = constant_flow_implicit_trajectory(m, flows[i], 2000);
    EXPECT_NEAR(a.burnout_velocity_m_s, imp.burnout_velocity_m_s, 1e-4);
    EXPECT_NEAR(a.burn_time_s, imp.burn_time_s, 1e-9);
  }
}

TEST(AdaptiveFlight, ThrottleLawReproducesTheClosedFormConstantQ) {
  // On the paper's model, T = m g + K q^2 is the paper's constant-q burn (Eq. 4b): closed form
  // Eqs. 5-9 with Gauss-Legendre h_r and coast Eqs. 14-16.
  const CaseSpec c = paper_case(4);
  const double q = 368.5454333960932;
  const Trajectory closed = constant_q_trajectory(c.paper_model(), q);
  const Trajectory a = fly_adaptive(flight_model(c), BurnProgram::kConstantQ, q, tol(1e-11, 1e-9));
  EXPECT_NEAR(a.burn_time_s, closed.burn_time_s, 1e-7);
  EXPECT_NEAR(a.burnout_velocity_m_s, closed.burnout_velocity_m_s, 1e-7);
  EXPECT_NEAR(a.burnout_altitude_m, closed.burnout_altitude_m, 1e-4);
  EXPECT_NEAR(a.apogee_m, closed.apogee_m, 1e-4);
}

TEST(AdaptiveFlight, ErrorFallsAsTheToleranceIsTightened) {
  const Spec spec = Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json",
                                    {"vehicle.mass_ratio=6"});
  const FlightModel f = flight_model(spec.at(0).spec);
  const double mdot = 20.0;
  const double reference =
      fly_adaptive(f, BurnProgram::kConstantFlow, mdot, tol(1e-13, 1e-11)).apogee_m;
  double previous = INFINITY;
  for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    const double err = std::abs(
        fly_adaptive(f, BurnProgram::kConstantFlow, mdot, tol(rtol, rtol * 1e-2)).apogee_m -
        reference);
    std::printf("[adaptive] rtol %.0e: apogee error %.3e m\n", rtol, err);
    EXPECT_LT(err, previous) << "rtol " << rtol;
    previous = err;
  }
  EXPECT_LT(previous, 1e-2);  // rtol 1e-10: below 1 cm on a ~400 km apogee
}

TEST(AdaptiveFlight, RefusesWhatCannotFly) {
  const FlightModel f = flight_model(paper_case(4));
  // Lift-off flow m_o g / v_j = 4.09 kg/s: below it the rocket cannot rise.
  EXPECT_THROW(fly_adaptive(f, BurnProgram::kConstantFlow, 3.0, {}), PhysicsError);
  EXPECT_THROW(fly_adaptive(f, BurnProgram::kConstantFlow, -1.0, {}), PhysicsError);
  // A rocket that climbs beyond the 1000 km top of the U.S. Standard Atmosphere 1976 flies on
  // (a vacuum above it; it was refused): without drag and under constant g its coast is
  // v_r^2 / (2 g) exactly (5249 km), to 1e-9 of the apogee by the integrator.
  const Spec high = Spec::from_text(R"({
    "vehicle": { "dry_mass_kg": 100, "mass_ratio": 30, "diameter_m": 0.1, "drag_coefficient": 0 },
    "engine": { "jet_velocity_m_s": 3000 },
    "atmosphere": { "model": "us1976" }
  })",
                                    "high.json");
  const FlightModel hf = flight_model(high.at(0).spec);
  const Trajectory t = fly_adaptive(hf, BurnProgram::kConstantFlow, 500.0, {});
  const double g = hf.gravity->at(0.0);
  EXPECT_GT(t.apogee_m, 1e6);
  EXPECT_NEAR(t.coast_altitude_m, t.burnout_velocity_m_s * t.burnout_velocity_m_s / (2 * g),
              1e-9 * t.apogee_m);
}

TEST(AdaptiveFlight, SamplesCoverBurnAndCoast) {
  const FlightModel f = flight_model(paper_case(4));
  std::vector<FlightSample> samples;
  const Trajectory t = fly_adaptive(f, BurnProgram::kConstantFlow, 6.18, {}, &samples);
  ASSERT_GT(samples.size(), 10u);
  EXPECT_EQ(samples.front().t_s, 0.0);
  EXPECT_STREQ(samples.front().phase, "burn");
  EXPECT_STREQ(samples.back().phase, "coast");
  EXPECT_DOUBLE_EQ(samples.back().h_m, t.apogee_m);
  EXPECT_EQ(samples.back().v_m_s, 0.0);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    EXPECT_GE(samples[i].t_s, samples[i - 1].t_s);
  }
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

TEST(AdaptiveFlight, AboveTheStandardsTopTheFlightCoastsOnInVacuum) {
  // An Isp 230 s rocket of 50 kg dry, 0.2 m, Cd 0.4, U.S. 1976 air and inverse-square gravity
  // (mu = g_s R^2) at mass ratio 8 passes the standard's 1000 km top (it failed every strategy:
  // "reaches ... above the 1000 km top"): every strategy flies, and constant flow and the
  // optimal program go above 1000 km. Above the top the air is a vacuum, so the coast keeps its
  // energy v^2/2 - mu/r (r = R + h) from the first sample above the top to the apogee, within
  // the integrator's tolerance (rtol 1e-10 a step: measured 4e-13 of mu / r over 5 to 8 steps),
  // and the apogee is the closed form's r_a = mu / (mu / r_1 - v_1^2 / 2) from that sample
  // (measured within 3e-6 m; the tolerance 1e-4 m is 1e-10 of the apogee).
  const Spec spec = Spec::from_text(
      R"({"vehicle": {"dry_mass_kg": 50, "mass_ratio": 8, "diameter_m": 0.2,
          "drag_coefficient": 0.4}, "engine": {"isp_s": 230},
          "atmosphere": {"model": "us1976"}, "gravity": {"model": "inverse_square"}})",
      "above the top");
  const CaseSpec& c = spec.at(0).spec;
  const CaseResult r = solve_case(
      c, {}, StrategySet::of({Strategy::kConstantQ, Strategy::kConstantMdot, Strategy::kOptimal}));
  ASSERT_TRUE(r.constant_q() && r.constant_mdot() && r.optimal());
  EXPECT_GT(r.constant_mdot()->trajectory.apogee_m, 1e6);
  EXPECT_GT(r.optimal()->trajectory.apogee_m, 1e6);
  const double R = 6371000.0, mu = 9.80665 * R * R, top = 1e6;
  const auto solver = make_case_solver(c);
  for (Strategy s : {Strategy::kConstantMdot, Strategy::kOptimal}) {
    const Simulation sim = solver->simulate(s, std::nullopt, 0);
    const TimeSeries& ts = sim.series;
    std::size_t first = ts.size();
    for (std::size_t i = 0; i < ts.size(); ++i) {
      if (ts.h_m[i] > top) {
        first = i;
        break;
      }
    }
    ASSERT_LT(first, ts.size());
    EXPECT_EQ(ts.phase[first], "coast");
    auto energy = [&](std::size_t i) {
      return 0.5 * ts.v_m_s[i] * ts.v_m_s[i] - mu / (R + ts.h_m[i]);
    };
    const double e1 = energy(first);
    double worst = 0.0;
    for (std::size_t i = first; i < ts.size(); ++i) {
      worst = std::max(worst, std::abs(energy(i) - e1));
      EXPECT_EQ(ts.dynamic_pressure_Pa[i], 0.0);
    }
    const double r_a = mu / (mu / (R + ts.h_m[first]) - 0.5 * ts.v_m_s[first] * ts.v_m_s[first]);
    std::printf(
        "%s: %zu samples above the top, energy drift %.3g of mu/r, apogee %.6f m, closed "
        "form %.6f m\n",
        strategy_id(s), ts.size() - first, worst / (mu / (R + top)),
        sim.summaries.front().second.apogee_m, r_a - R);
    EXPECT_LT(worst, 1e-10 * mu / (R + top)) << strategy_id(s);
    EXPECT_NEAR(sim.summaries.front().second.apogee_m, r_a - R, 1e-4) << strategy_id(s);
    EXPECT_NEAR(ts.h_m.back(), r_a - R, 1e-4) << strategy_id(s);
  }
}

}  // namespace
}  // namespace apogee

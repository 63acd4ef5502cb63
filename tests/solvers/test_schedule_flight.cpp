// A mass-flow schedule flown open loop (solvers/schedule_flight.hpp): against the adaptive
// constant-flow flight (a schedule of one flow), with less and more propellant than the schedule
// burns, and the optimal program's schedule against the optimum it samples.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "apogee/case/case_solver.hpp"
#include "apogee/case/dispersion.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/solvers/schedule_flight.hpp"

namespace apogee {
namespace {

CaseSpec paper(double r, const std::string& more = "") {
  std::vector<std::string> sets = {"vehicle.mass_ratio=" + std::to_string(r)};
  if (!more.empty())
    sets.push_back(more);
  return Spec::paper_default(sets).at(0).spec;
}

TEST(ScheduleFlight, OneFlowIsTheConstantFlowFlight) {
  // A schedule of 8.6 kg/s over [0, 10 s] on the paper's rocket at r = 4 (600 kg: 69.8 s): the
  // burn continues at the last flow until the propellant is gone, so it is the constant-flow
  // flight; at r = 1.2 (40 kg: 4.65 s) the schedule is cut where the propellant runs out. Both
  // against fly_adaptive's constant flow, whose steps differ: agreement to the integrators'
  // tolerance (rtol 1e-10: 1e-8 of the apogee).
  for (double r : {4.0, 1.2}) {
    const CaseSpec c = paper(r);
    const FlightModel f = flight_model(c);
    const AdaptiveSettings s = adaptive_settings(c);
    const double mdot = 8.6;
    const Trajectory ref = fly_adaptive(f, BurnProgram::kConstantFlow, mdot, s);
    const Trajectory t = fly_schedule(f, {0.0, {0.0, 10.0}, {mdot, mdot}}, s);
    EXPECT_NEAR(t.burn_time_s, ref.burn_time_s, 1e-9 * ref.burn_time_s) << r;
    EXPECT_NEAR(t.apogee_m, ref.apogee_m, 1e-8 * ref.apogee_m) << r;
    EXPECT_NEAR(t.burnout_velocity_m_s, ref.burnout_velocity_m_s, 1e-8 * ref.burnout_velocity_m_s);
  }
}

TEST(ScheduleFlight, TheOptimalProgramsScheduleReproducesTheOptimum) {
  // The semi-analytic optimum at r = 6 sampled 101 times a phase (an impulse, the singular
  // arc): the linear flow between samples reproduces its apogee to 1e-8 (measured 6e-10).
  const CaseSpec c = paper(6);
  const CaseResult r = solve_case(c, {}, StrategySet::of({Strategy::kOptimal}));
  const SampleCase same = [&c](const CaseParameters&) { return c; };
  DispersionSettings s;
  s.samples = 2;
  s.selection = StrategySet::of({Strategy::kOptimal});
  const DispersionResult d = run_dispersion(c, same, s);
  const StrategyDispersion& o = d.strategies.at(0);
  ASSERT_TRUE(o.schedule);
  EXPECT_NEAR(o.schedule->impulse_kg, r.optimal()->as<GoddardResult>()->impulse_mass, 1e-12 * 1000);
  const double h = r.optimal()->trajectory.apogee_m;
  EXPECT_NEAR(o.schedule_nominal_apogee_m, h, 1e-8 * h);
  EXPECT_EQ(o.flights[0].apogee_m, o.schedule_nominal_apogee_m);  // the sample is the nominal case
}

TEST(ScheduleFlight, NoScheduleIsRefused) {
  const CaseSpec c = paper(4);
  const FlightModel f = flight_model(c);
  const AdaptiveSettings s = adaptive_settings(c);
  EXPECT_THROW(fly_schedule(f, {0.0, {0.0}, {1.0}}, s), PhysicsError);
  EXPECT_THROW(fly_schedule(f, {0.0, {0.0, 1.0}, {5.0, -1.0}}, s), PhysicsError);
  EXPECT_THROW(fly_schedule(f, {0.0, {1.0, 0.5}, {9.0, 9.0}}, s), PhysicsError);
  EXPECT_THROW(fly_schedule(f, {0.0, {0.0, 1.0}, {9.0, 0.0}}, s), PhysicsError);  // ends at 0
}

}  // namespace
}  // namespace apogee

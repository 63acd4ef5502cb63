// Shooting on the switching times (src/solvers/switching_shooting.cpp) against independent
// references: the closed-form bounded optimum of the paper's model (solve_goddard), the optimum
// from the necessary conditions in U.S. 1976 air (solve_indirect: costates, not the apogee's
// derivatives), the direct method, and the apogee itself around the solution (a maximum: every
// switching time moved either way flies lower).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apogee/case/case_solver.hpp"
#include "apogee/core/error.hpp"
#include "apogee/core/units.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/paper/goddard.hpp"
#include "apogee/solvers/switching_shooting.hpp"
#include "support/paper_case.hpp"

namespace apogee {
namespace {

using testing_support::paper_model;

CaseSpec us1976(const std::vector<std::string>& sets) {
  return Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json", sets).at(0).spec;
}

CaseSpec cd_mach_nozzle(const std::vector<std::string>& sets) {
  return Spec::from_file(
             std::string(APOGEE_SOURCE_DIR) + "/tests/regression/cd_mach_nozzle/spec.json", sets)
      .at(0)
      .spec;
}

// No parameter of the solution moved by +-step (s; an impulse's speed by 10 step m/s) flies
// higher: a local maximum, checked on the apogee alone (a flat direction, a switch that an event
// decides, flies the same), to the apogee's scatter with the steps and event locations of a
// flight (measured up to 2.5e-8 of it; allowed 5e-8). Durations at 0 are moved up only. A moved
// structure that cannot be flown (an arc started on a Cd(Mach) kink chatters past the
// shooting's step limit) is outside the structures the shooting compares, as in solve_shooting;
// at least one move of each parameter must fly.
void expect_local_maximum(const DirectProblem& problem, IndirectSettings settings,
                          const ShootingResult& r, double step) {
  settings.check = false;
  settings.max_steps = ShootingSettings{}.max_steps;
  const double top = r.program.flight.apogee_m;
  for (std::size_t i = 0; i < r.structure.parameters.size(); ++i) {
    int flown = 0;
    const double by = r.structure.phases[i] == GoddardPhase::kImpulse ? 10.0 * step : step;
    for (double sign : {-1.0, 1.0}) {
      ProgramStructure moved = r.structure;
      if (moved.parameters[i] + sign * by < 0.0)
        continue;
      moved.parameters[i] += sign * by;
      try {
        const double h = fly_structure(problem, settings, moved).flight.apogee_m;
        EXPECT_LT(h, top + 5e-8 * top)
            << "parameter " << i << " moved by " << sign * by << ": " << h - top << " m";
        ++flown;
      } catch (const PhysicsError&) {
      }
    }
    EXPECT_GE(flown, 1) << "parameter " << i;
  }
}

TEST(Shooting, BoundedPaperModelMatchesTheClosedForm) {
  // From a start 20 % off: full thrust for 0.8 of the closed form's boost, then the arc.
  for (double bound : {2.0, 5.0}) {
    const PaperModel m = paper_model(6.0);
    const double t_max = bound * m.m_o * m.g;
    const GoddardResult exact = solve_goddard(m, t_max);
    const DirectProblem problem = paper_direct_problem(m, t_max);
    const ProgramStructure start{{GoddardPhase::kBoost, GoddardPhase::kArc},
                                 {0.8 * exact.boost_end.t}};
    const ShootingResult r = solve_shooting(problem, {}, start);
    EXPECT_TRUE(r.converged) << r.status;
    std::printf("bound %g: boost %.9f s (closed form %.9f s), %s, %d iterations\n", bound,
                r.program.phases[0].t_end, exact.boost_end.t, r.status.c_str(), r.iterations);
    EXPECT_EQ(r.program.structure, "full_thrust_arc_coast");
    EXPECT_NEAR(r.program.flight.apogee_m, exact.trajectory.apogee_m,
                1e-9 * exact.trajectory.apogee_m)
        << "bound " << bound;
    // The switch onto the arc is an event (the surface reached), the duration a bound on it.
    EXPECT_NEAR(r.program.phases[0].t_end, exact.boost_end.t, 1e-8 * exact.boost_end.t);
  }
}

TEST(Shooting, BoundedArcExitInUs1976AgreesWithTheNecessaryConditions) {
  // The exit from the arc to full thrust before burnout, which solve_indirect finds from the
  // switching function at burnout (costates), is here the apogee's stationary point. Start:
  // the 12-segment direct method's structure and segment times.
  const CaseSpec c = us1976({"vehicle.mass_ratio=4", "engine.max_thrust_to_weight=3"});
  const DirectProblem problem = general_direct_problem(flight_model(c), c);
  const IndirectSettings settings = indirect_settings(c);
  const IndirectResult ind = solve_indirect(problem, settings);
  ASSERT_TRUE(ind.checks.satisfied) << ind.checks.failure;
  const DirectResult direct = solve_direct(problem, general_direct_settings());
  const ProgramStructure start = structure_from_direct(problem, direct);
  const ShootingResult r = solve_shooting(problem, settings, start);
  EXPECT_TRUE(r.converged) << r.status;
  EXPECT_EQ(r.program.structure, ind.structure);
  EXPECT_EQ(r.program.structure, "full_thrust_arc_full_thrust_coast");
  const double h = ind.flight.apogee_m;
  std::printf("indirect %.6f m, shooting %.6f m (direct %.6f m); arc exit %.6f s vs %.6f s\n", h,
              r.program.flight.apogee_m, direct.flight.apogee_m, *ind.arc_exit_time,
              r.program.phases[1].t_end);
  // The two programs are one: flown again at tolerances / 100 they agree to 36 um (measured
  // 1.8e-10 of the apogee; allowed 1e-9). At the settings (rtol 1e-10) the apogees differ by
  // their flights' integration errors: measured 1.4 mm (7.2e-9), the errors (the apogee minus
  // that at tolerances / 100) 2.1 mm and 3.5 mm: allowed 3e-8, their sum.
  IndirectSettings fine = settings;
  fine.check = false;
  fine.max_steps = ShootingSettings{}.max_steps;
  fine.rtol /= 100.0;
  fine.atol /= 100.0;
  const std::optional<ProgramStructure> indirect_structure = structure_of(ind);
  ASSERT_TRUE(indirect_structure.has_value());
  EXPECT_NEAR(fly_structure(problem, fine, r.structure).flight.apogee_m,
              fly_structure(problem, fine, *indirect_structure).flight.apogee_m, 1e-9 * h);
  EXPECT_NEAR(r.program.flight.apogee_m, h, 3e-8 * h);
  EXPECT_GT(r.program.flight.apogee_m, direct.flight.apogee_m);
  // The apogee is flat in the exit to second order, so the few millimetres of its scatter
  // (above) move the stationary exit by up to hundredths of a second: measured 2 to 23 ms.
  EXPECT_NEAR(r.program.phases[1].t_end, *ind.arc_exit_time, 0.1);
  expect_local_maximum(problem, settings, r, 0.5);
}

TEST(Shooting, FlyStructureRepeatsTheIndirectProgram) {
  // The phases and durations of solve_indirect's program flown again by fly_structure.
  const CaseSpec c = us1976({"vehicle.mass_ratio=6", "engine.max_thrust_to_weight=3"});
  const DirectProblem problem = general_direct_problem(flight_model(c), c);
  IndirectSettings settings = indirect_settings(c);
  settings.check = false;
  const IndirectResult ind = solve_indirect(problem, settings);
  const std::optional<ProgramStructure> s = structure_of(ind);
  ASSERT_TRUE(s.has_value());
  const IndirectResult again = fly_structure(problem, settings, *s);
  EXPECT_EQ(again.structure, ind.structure);
  EXPECT_NEAR(again.flight.apogee_m, ind.flight.apogee_m, 1e-9 * ind.flight.apogee_m);
  EXPECT_NEAR(again.flight.burn_time_s, ind.flight.burn_time_s, 1e-9 * ind.flight.burn_time_s);
}

TEST(Shooting, ASecondBoundaryArcKeepsTheLimitsAndBeatsTheDirectMethodSlow) {
  // U.S. 1976, r = 4, 5 g and 50 kPa: the acceleration limit after a short boundary arc drives
  // q back onto the limit, a structure solve_indirect does not build. Its optimum lies between
  // those of 45 kPa and 55 kPa (both from the necessary conditions), within both limits, and
  // no lower than the direct method's (which holds the limits at its RK4 nodes only).
  auto optimal = [](const std::string& q_max) {
    return *solve_case(us1976({"vehicle.mass_ratio=4", "vehicle.max_acceleration_g=5",
                               "vehicle.max_dynamic_pressure_Pa=" + q_max}),
                       {}, StrategySet::of({Strategy::kOptimal}))
                .optimal();
  };
  const OptimalProgram tight = optimal("45000"), band = optimal("50000"), loose = optimal("55000");
  ASSERT_STREQ(method_id(tight.solution), "indirect");
  ASSERT_STREQ(method_id(loose.solution), "indirect");
  ASSERT_STREQ(method_id(band.solution), "shooting") << band.fallback_reason.value_or("");
  const ShootingResult& r = band.as<GeneralShootingOptimum>()->result;
  std::printf("45 kPa %.3f m, 50 kPa %.3f m (%s, direct %.3f m), 55 kPa %.3f m\n",
              tight.trajectory.apogee_m, band.trajectory.apogee_m, r.program.structure.c_str(),
              band.direct()->result.flight.apogee_m, loose.trajectory.apogee_m);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(band.trajectory.apogee_m, tight.trajectory.apogee_m);
  EXPECT_LT(band.trajectory.apogee_m, loose.trajectory.apogee_m);
  EXPECT_GT(band.trajectory.apogee_m, band.direct()->result.flight.apogee_m);
  EXPECT_TRUE(band.broken_limits.empty());
  EXPECT_LE(band.loads.dynamic_pressure_Pa.value, 50000.0 * (1.0 + 1e-6));
  EXPECT_LE(band.loads.acceleration_m_s2.value, 5.0 * units::kStandardGravity * (1.0 + 1e-9));
}

TEST(Shooting, AMachHoldUnderABoundOrALimitSlow) {
  // cd_mach_nozzle within 10 g, and within 5 launch weights: the arc meets the table's Mach 3
  // kink, where solve_indirect builds no hold under a bound or a limit. The direct method's
  // segments name the hold; the shooting flies it, above the direct method and at a local
  // maximum of the apogee.
  for (const char* limit : {"vehicle.max_acceleration_g=10", "engine.max_thrust_to_weight=5"}) {
    const CaseSpec c = cd_mach_nozzle({limit});
    const OptimalProgram o = *solve_case(c, {}, StrategySet::of({Strategy::kOptimal})).optimal();
    ASSERT_STREQ(method_id(o.solution), "shooting")
        << limit << ": " << o.fallback_reason.value_or("");
    const ShootingResult& r = o.as<GeneralShootingOptimum>()->result;
    std::printf("%s: %s %.3f m (direct %.3f m), %d iterations, %d flights, stationarity %.2g\n",
                limit, r.program.structure.c_str(), o.trajectory.apogee_m,
                o.direct()->result.flight.apogee_m, r.iterations, r.flights, r.stationarity);
    EXPECT_NE(r.program.structure.find("mach_hold"), std::string::npos) << limit;
    EXPECT_GT(o.trajectory.apogee_m, o.direct()->result.flight.apogee_m) << limit;
    EXPECT_LT(std::abs(o.apogee_error_estimate_m.value()), 1e-6 * o.trajectory.apogee_m);
    const DirectProblem problem = general_direct_problem(flight_model(c), c);
    expect_local_maximum(problem, indirect_settings(c), r, 0.5);
  }
}

TEST(Shooting, TheDirectMethodAtManySegmentsConfirmsABoundedKinkStructureSlow) {
  // cd_mach_nozzle within 5 launch weights (full thrust, arc, full thrust, the Mach 3 hold, arc):
  // the direct method, from the failed indirect program on N segments, comes to the shooting's
  // apogee within the 1e-6. Measured gaps 2.2e-7 (N = 48), -1.9e-7 (64); from the shot
  // program's burn time instead, 4.7e-6 (24), -9.5e-7 (48), 9.8e-7 (64): SLSQP stops within a
  // few 1e-7 of the optimum, on either side of it (within its RK4 integration error).
  const CaseSpec c = cd_mach_nozzle({"engine.max_thrust_to_weight=5"});
  const OptimalProgram o = *solve_case(c, {}, StrategySet::of({Strategy::kOptimal})).optimal();
  ASSERT_STREQ(method_id(o.solution), "shooting") << o.fallback_reason.value_or("");
  const DirectProblem problem = general_direct_problem(flight_model(c), c);
  const IndirectResult failed = solve_indirect(problem, indirect_settings(c));
  const double h = o.trajectory.apogee_m;
  for (int n : {48, 64}) {
    DirectSettings settings = general_direct_settings();
    settings.segments = n;
    const DirectResult d = solve_direct(
        problem, settings, indirect_warm_start(problem, indirect_settings(c), failed, n));
    std::printf("N = %d: direct %.4f m, shooting %.4f m, gap %.3g\n", n, d.flight.apogee_m, h,
                (h - d.flight.apogee_m) / h);
    EXPECT_LT(std::abs(h - d.flight.apogee_m), 1e-6 * h) << n;
  }
}

TEST(Shooting, JumpsAcrossKinksFromTheFailedIndirectProgramSlow) {
  // cd_mach_nozzle unbounded, within 150 kPa (a jump and a hold of the indirect program pass the
  // limit) and at 0.5 m (H drifts on a 45 g stretch of an arc): the shooting from the indirect
  // program, its jump a parameter, is stationary, within the limit, above the direct method,
  // and no switch moved either way flies higher. Within 150 kPa it cannot fly above the
  // optimum without the limit (a looser problem).
  const double free_apogee =
      solve_case(cd_mach_nozzle({}), {}, StrategySet::of({Strategy::kOptimal}))
          .optimal()
          ->trajectory.apogee_m;
  for (const char* set : {"vehicle.max_dynamic_pressure_Pa=150000", "vehicle.diameter_m=0.5"}) {
    const CaseSpec c = cd_mach_nozzle({set});
    const OptimalProgram o = *solve_case(c, {}, StrategySet::of({Strategy::kOptimal})).optimal();
    ASSERT_STREQ(method_id(o.solution), "shooting")
        << set << ": " << o.fallback_reason.value_or("");
    const ShootingResult& r = o.as<GeneralShootingOptimum>()->result;
    std::printf("%s: %s %.3f m from the %s program (direct %.3f m)\n", set,
                r.program.structure.c_str(), o.trajectory.apogee_m,
                o.as<GeneralShootingOptimum>()->start.c_str(), o.direct()->result.flight.apogee_m);
    EXPECT_EQ(o.as<GeneralShootingOptimum>()->start, "indirect") << set;
    EXPECT_NE(r.program.structure.find("arc_impulse_arc"), std::string::npos) << set;
    EXPECT_GT(o.trajectory.apogee_m, o.direct()->result.flight.apogee_m) << set;
    EXPECT_TRUE(o.broken_limits.empty()) << set;
    if (c.max_dynamic_pressure_Pa) {
      EXPECT_LE(o.loads.dynamic_pressure_Pa.value, *c.max_dynamic_pressure_Pa * (1.0 + 1e-6));
      EXPECT_LT(o.trajectory.apogee_m, free_apogee);
    }
    const DirectProblem problem = general_direct_problem(flight_model(c), c);
    expect_local_maximum(problem, indirect_settings(c), r, 0.5);
  }
}

TEST(Shooting, StructuresThatDoNotFitTheProblemAreRefused) {
  const PaperModel m = paper_model(4.0);
  const DirectProblem unbounded = paper_direct_problem(m);
  const DirectProblem bounded = paper_direct_problem(m, 3.0 * m.m_o * m.g);
  using P = GoddardPhase;
  EXPECT_THROW(fly_structure(unbounded, {}, {{P::kBoost, P::kArc}, {1.0}}), std::invalid_argument);
  EXPECT_THROW(fly_structure(bounded, {}, {{P::kImpulse, P::kArc}, {100.0}}),
               std::invalid_argument);
  EXPECT_THROW(fly_structure(bounded, {}, {{P::kBoost, P::kMaxQ}, {1.0}}), std::invalid_argument);
  EXPECT_THROW(fly_structure(bounded, {}, {{P::kBoost, P::kMachHold}, {1.0}}),
               std::invalid_argument);
  EXPECT_THROW(fly_structure(bounded, {}, {{P::kBoost, P::kArc}, {-1.0}}), std::invalid_argument);
  EXPECT_THROW(fly_structure(bounded, {}, {{P::kBoost, P::kArc}, {}}), std::invalid_argument);
  EXPECT_THROW(fly_structure(bounded, {}, {{P::kBoost, P::kCoast}, {1.0}}), std::invalid_argument);
  // An impulse of the whole propellant is its own structure: no switching time.
  const ShootingResult pure = solve_shooting(unbounded, {}, {{P::kImpulse}, {}});
  EXPECT_EQ(pure.program.structure, "impulse_coast");
  EXPECT_EQ(pure.iterations, 0);
}

}  // namespace
}  // namespace apogee

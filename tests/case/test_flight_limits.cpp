// Flight loads and limits (case/flight_limits.hpp): the peaks against closed forms and the
// paper's implicit scheme, the limited optima against roots found independently, every limit in
// U.S. 1976 air, the motor's time scale under a limit, infeasible limits and impulse flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <fmt/format.h>
#include <boost/math/tools/minima.hpp>

#include "apogee/case/case_solver.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/core/units.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/paper/coast.hpp"
#include "apogee/paper/goddard.hpp"
#include "apogee/paper/goddard_max_q.hpp"
#include "apogee/paper/optimum.hpp"

namespace apogee {
namespace {

CaseSpec paper(double r, const std::vector<std::string>& more = {}) {
  std::vector<std::string> sets = {fmt::format("vehicle.mass_ratio={}", r)};
  sets.insert(sets.end(), more.begin(), more.end());
  return Spec::paper_default(sets).at(0).spec;
}

// The implicit scheme's burnout velocity, Richardson-extrapolated from N = 4000 and 2000.
double implicit_v_r(const PaperModel& m, double mdot) {
  const double fine = constant_flow_implicit_trajectory(m, mdot, 4000).burnout_velocity_m_s;
  const double coarse = constant_flow_implicit_trajectory(m, mdot, 2000).burnout_velocity_m_s;
  return (4 * fine - coarse) / 3;
}

TEST(FlightLoads, PaperConstantFlowPeaksAtBurnoutAtHalfRhoVSquared) {
  // Constant air, constant flow: v rises to burnout, so q = 1/2 rho v^2 peaks there. The loads
  // are read at the nodes of the implicit scheme that gives the reported trajectory (N = 100),
  // so the peak is 1/2 rho v_r^2 of the reported v_r (to round-off) at the burnout time; and
  // that v_r is within the scheme's error of the converged one (Richardson from N = 4000 and
  // 2000, error ~1e-9 m/s): the second-order scheme at N = 100 leaves ~1e-5 relative.
  for (double r : {4.0, 6.0, 8.0}) {
    const CaseSpec c = paper(r);
    const CaseResult res = solve_case(c);
    const StrategyOptimum& f = *res.constant_mdot();
    const double v_r = f.trajectory.burnout_velocity_m_s;
    const double q_r = 0.5 * c.air_density_kg_m3 * v_r * v_r;
    EXPECT_NEAR(f.loads.dynamic_pressure_Pa.value, q_r, 1e-12 * q_r) << "r = " << r;
    EXPECT_NEAR(f.loads.dynamic_pressure_Pa.time_s, f.trajectory.burn_time_s, 1e-9);
    const double v_converged = implicit_v_r(c.paper_model(), f.decision);
    EXPECT_NEAR(v_r, v_converged, 1e-4 * v_converged) << "r = " << r;
    // The thrust mdot v_j is constant; constant q's peak thrust is at launch: m_o g + K q^2.
    EXPECT_NEAR(f.loads.thrust_N.value, f.decision * c.jet_velocity_m_s, 1e-9);
    const StrategyOptimum& q = *res.constant_q();
    const double t0 =
        c.launch_mass_kg * c.gravity_m_s2 + c.drag_constant_kg_m() * q.decision * q.decision;
    EXPECT_NEAR(q.loads.thrust_N.value, t0, 1e-9 * t0);
    EXPECT_EQ(q.loads.thrust_N.time_s, 0.0);
    EXPECT_FALSE(q.limited);  // no limits: the unconstrained optimum, as before
  }
}

TEST(FlightLoads, APeakTakenAsTheSamplesComeIsTheSeriesPeak) {
  // PeakTracker against loads_of on the same one-phase series: peaks inside (refined by the
  // parabola), at either end (not refined), ties (the first), NaN neighbours (not refined).
  const std::vector<std::vector<double>> cases = {{1.0, 3.0, 4.0, 3.5, 2.0},
                                                  {5.0, 4.0, 3.0},
                                                  {1.0, 2.0, 7.0},
                                                  {1.0, 4.0, 4.0, 1.0},
                                                  {NAN, 4.0, 3.0, 1.0},
                                                  {1.0, 2.0, 5.0, NAN, 2.0},
                                                  {NAN, NAN},
                                                  {2.0},
                                                  {0.0, 1.0, 1.5, 1.4, 1.6, 0.1}};
  for (const std::vector<double>& y : cases) {
    TimeSeries s;
    PeakTracker tracker;
    for (std::size_t i = 0; i < y.size(); ++i) {
      const double t = 0.5 * static_cast<double>(i * i) + static_cast<double>(i);  // unequal steps
      s.push("burn", t, 1.0, 1.0, y[i], 0.0, 0.0);
      tracker.add(t, y[i]);
    }
    s.a_m_s2 = s.mach = s.dynamic_pressure_Pa = s.drag_N = std::vector<double>(y.size(), 0.0);
    const Peak series = loads_of(s).thrust_N, streamed = tracker.peak();
    if (std::isnan(series.value)) {
      EXPECT_TRUE(std::isnan(streamed.value));
      continue;
    }
    EXPECT_EQ(streamed.value, series.value) << y.size();
    EXPECT_EQ(streamed.time_s, series.time_s) << y.size();
  }
}

TEST(FlightLimits, MaxQBelowThePeakPutsBurnoutAtTheLimitSpeed) {
  // r = 6 with max-q at 90 % of the constant-flow optimum's peak: the limited optimum burns
  // out exactly at v_lim = sqrt(2 q_max / rho). Independently: the flow whose implicit-scheme
  // burnout velocity is v_lim, by TOMS 748 on implicit_v_r; the apogee at that flow by the
  // implicit scheme (Richardson).
  const CaseSpec free_case = paper(6);
  const double peak = solve_case(free_case).constant_mdot()->loads.dynamic_pressure_Pa.value;
  const double q_max = 0.9 * peak;
  const CaseSpec c = paper(6, {fmt::format("vehicle.max_dynamic_pressure_Pa={:.17g}", q_max)});
  const StrategyOptimum f = *solve_case(c).constant_mdot();
  ASSERT_TRUE(f.limited);
  EXPECT_EQ(f.limited->active, "vehicle.max_dynamic_pressure_Pa");
  const double v_lim = std::sqrt(2 * q_max / c.air_density_kg_m3);
  EXPECT_NEAR(f.trajectory.burnout_velocity_m_s, v_lim, 1e-7 * v_lim);
  const PaperModel m = c.paper_model();
  const double mdot = solve_bracketed([&](double x) { return implicit_v_r(m, x) - v_lim; },
                                      0.95 * f.decision, f.limited->unconstrained_decision)
                          .root();
  EXPECT_NEAR(f.decision, mdot, 1e-7 * mdot);
  const double h_fine = constant_flow_implicit_trajectory(m, mdot, 4000).apogee_m;
  const double h_coarse = constant_flow_implicit_trajectory(m, mdot, 2000).apogee_m;
  EXPECT_NEAR(f.trajectory.apogee_m, (4 * h_fine - h_coarse) / 3, 1e-6 * h_fine);
  EXPECT_LT(f.trajectory.apogee_m, f.limited->unconstrained.trajectory.apogee_m);
}

TEST(FlightLimits, AnAccelerationLimitBindsBothStrategies) {
  // r = 4: the optima reach 1.7 g (sensed); a 1.5 g limit binds. The limited burns reach it
  // exactly (their peaks are interior: the parabola's refinement error is below 1e-9 here).
  const CaseSpec c = paper(4, {"vehicle.max_acceleration_g=1.5"});
  const CaseResult r = solve_case(c);
  for (const StrategyOptimum* s : {r.constant_q(), r.constant_mdot()}) {
    ASSERT_TRUE(s->limited);
    EXPECT_EQ(s->limited->active, "vehicle.max_acceleration_g");
    EXPECT_NEAR(s->loads.acceleration_m_s2.value, 1.5 * units::kStandardGravity, 1e-8);
    EXPECT_GT(s->limited->unconstrained.loads.acceleration_m_s2.value,
              1.5 * units::kStandardGravity);
    EXPECT_LT(s->decision, s->limited->unconstrained_decision);
  }
  // Each limit's cost: a burn just inside the limit flies lower than the unconstrained optimum.
  EXPECT_LT(r.constant_q()->trajectory.apogee_m,
            r.constant_q()->limited->unconstrained.trajectory.apogee_m);
}

TEST(FlightLimits, EveryLimitInStandardAir) {
  // configs/us1976.json at r = 4, each limit alone at 70 % of the unconstrained peak: the
  // limited optimum sits on it and flies lower.
  const Spec base = Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json",
                                    {"vehicle.mass_ratio=4"});
  const CaseResult free = solve_case(base.at(0).spec);
  struct Limit {
    const char* key;
    Peak FlightLoads::*peak;
    double scale;  // the spec's unit per SI
  };
  const double w0 = base.at(0).spec.launch_mass_kg * units::kStandardGravity;
  for (const Limit& l :
       {Limit{"engine.max_thrust_to_weight", &FlightLoads::thrust_N, 1 / w0},
        Limit{"vehicle.max_acceleration_g", &FlightLoads::acceleration_m_s2,
              1 / units::kStandardGravity},
        Limit{"vehicle.max_dynamic_pressure_Pa", &FlightLoads::dynamic_pressure_Pa, 1.0}}) {
    for (bool cq : {true, false}) {
      const StrategyOptimum& f = cq ? *free.constant_q() : *free.constant_mdot();
      const double limit = 0.7 * (f.loads.*l.peak).value;
      if (limit * l.scale <= 1.0)
        continue;  // a thrust or acceleration limit must exceed the weight
      const Spec s = Spec::from_file(
          std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json",
          {"vehicle.mass_ratio=4", fmt::format("{}={:.17g}", l.key, limit * l.scale)});
      const CaseResult r = solve_case(
          s.at(0).spec, {}, StrategySet::of({cq ? Strategy::kConstantQ : Strategy::kConstantMdot}));
      const StrategyOptimum& g = cq ? *r.constant_q() : *r.constant_mdot();
      ASSERT_TRUE(g.limited) << l.key;
      EXPECT_EQ(g.limited->active, l.key) << l.key << " cq " << cq;
      EXPECT_NEAR((g.loads.*l.peak).value, limit, 1e-6 * limit) << l.key << " cq " << cq;
      EXPECT_LT(g.trajectory.apogee_m, f.trajectory.apogee_m) << l.key;
    }
  }
}

TEST(FlightLimits, NoBurnWithinTheLimitIsInfeasibleWithTheReason) {
  // U.S. 1976 air at r = 4: the mildest constant flow (just above the lift-off flow) ends at
  // 3.9 g, drag being small up there; a 3 g limit leaves no constant flow, while constant q
  // (whose thrust falls with the mass) still flies within it.
  const Spec s = Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json",
                                 {"vehicle.mass_ratio=4", "vehicle.max_acceleration_g=3"});
  const CaseResult r = solve_case(s.at(0).spec, {},
                                  StrategySet::of({Strategy::kConstantQ, Strategy::kConstantMdot}));
  ASSERT_TRUE(r.constant_mdot()->limited);
  EXPECT_NE(r.constant_mdot()->limited->infeasible.find(
                "no constant-flow burn keeps within vehicle.max_acceleration_g"),
            std::string::npos);
  EXPECT_TRUE(r.constant_q()->limited->infeasible.empty());
  EXPECT_EQ(r.constant_q()->limited->active, "vehicle.max_acceleration_g");
}

TEST(FlightLimits, TheImpulseOfTheUnboundedOptimumIsFlagged) {
  const CaseResult free = solve_case(paper(6));
  EXPECT_TRUE(free.optimal()->loads.impulse);
  EXPECT_TRUE(impulse_like(free.optimal()->loads));
  const CaseResult bounded = solve_case(paper(6, {"engine.max_thrust_to_weight=5"}));
  EXPECT_FALSE(bounded.optimal()->loads.impulse);
  EXPECT_FALSE(impulse_like(bounded.optimal()->loads));
  const double t_max = *paper(6, {"engine.max_thrust_to_weight=5"}).max_thrust_N();
  EXPECT_NEAR(bounded.optimal()->loads.thrust_N.value, t_max, 1e-9 * t_max);
  EXPECT_TRUE(bounded.optimal()->broken_limits.empty());
}

TEST(FlightLoads, TheUnboundedOptimumPeaksWhereTheImpulseEnds) {
  // After the impulse the speed falls along the arc and the coast (docs/theory/goddard.md "Thrust
  // along the arc"), so the dynamic pressure and the Mach number peak at the impulse's end
  // speed v_0 at t = 0: 1/2 rho v_0^2 and v_0 / a. The loads (the arc's ends only) match that
  // closed form and the loads of simulate's 101 samples a phase, which sees the whole arc.
  for (double r : {1.5, 2.0, 4.0, 6.0, 8.0, 12.0}) {
    const CaseSpec c = paper(r);
    const CaseResult res = solve_case(c, {}, StrategySet::of({Strategy::kOptimal}));
    const FlightLoads& l = res.optimal()->loads;
    const GoddardResult& g = *res.optimal()->as<GoddardResult>();
    const double v_0 = g.has_arc ? g.boost_end.v : g.burnout.v_r;
    const double q_0 = 0.5 * c.air_density_kg_m3 * v_0 * v_0;
    EXPECT_NEAR(l.dynamic_pressure_Pa.value, q_0, 1e-12 * q_0) << "r = " << r;
    EXPECT_EQ(l.dynamic_pressure_Pa.time_s, 0.0) << "r = " << r;
    const Simulation dense = make_case_solver(c)->simulate(Strategy::kOptimal, {}, 50);
    const FlightLoads d = loads_of(dense.series);
    EXPECT_EQ(l.dynamic_pressure_Pa.value, d.dynamic_pressure_Pa.value) << "r = " << r;
    EXPECT_EQ(l.mach.value, d.mach.value) << "r = " << r;
    EXPECT_EQ(l.mach.time_s, d.mach.time_s) << "r = " << r;
    EXPECT_TRUE(l.shortest_phase_s == d.shortest_phase_s ||
                (std::isnan(l.shortest_phase_s) && std::isnan(d.shortest_phase_s)))
        << "r = " << r;
    EXPECT_TRUE(l.impulse && d.impulse);
  }
}

TEST(FlightLimits, ImpulseLikeBurnsByPeakAccelerationAndByPhaseLength) {
  // The two thresholds besides an impulse (flight_limits.hpp): a peak above 100 g, a burn phase
  // under 1 ms; a load just inside both is flyable. The direct method's program on the paper's
  // unbounded case has a first segment of microseconds at an enormous flow: impulse-like.
  FlightLoads l;
  l.acceleration_m_s2.value = 99.9 * units::kStandardGravity;
  l.shortest_phase_s = 1.1e-3;
  EXPECT_FALSE(impulse_like(l));
  l.acceleration_m_s2.value = 100.1 * units::kStandardGravity;
  ASSERT_TRUE(impulse_like(l));
  EXPECT_NE(impulse_like(l)->find("100.1 g (above 100 g)"), std::string::npos) << *impulse_like(l);
  l.acceleration_m_s2.value = 10 * units::kStandardGravity;
  l.shortest_phase_s = 0.9e-3;
  ASSERT_TRUE(impulse_like(l));
  EXPECT_NE(impulse_like(l)->find("0.0009 s (under 0.001 s)"), std::string::npos)
      << *impulse_like(l);
  const CaseResult direct = solve_case(paper(4, {"solver.optimal_method=direct"}), {},
                                       StrategySet::of({Strategy::kOptimal}));
  ASSERT_STREQ(method_id(direct.optimal()->solution), "direct");
  EXPECT_FALSE(direct.optimal()->loads.impulse);
  ASSERT_TRUE(impulse_like(direct.optimal()->loads));
  EXPECT_GT(direct.optimal()->loads.acceleration_m_s2.value, 100 * units::kStandardGravity);
}

TEST(FlightLimits, AThrustBoundEqualToTheAccelerationLimitAtLaunch) {
  // r = 6 within 4 g: the acceleration limit's thrust m a_max + D starts at m_o a_max and falls
  // (the mass falls, the drag starts from 0), so a bound T_max = m_o a_max (4 launch weights)
  // never binds: the optimum is the one with a looser bound (4.001), and within the limit. (The
  // tie once started the bound's phase on its own switching root, which never fired: 4.63 g.)
  auto optimal = [](const std::string& tw) {
    return *solve_case(
                paper(6, {"vehicle.max_acceleration_g=4", "engine.max_thrust_to_weight=" + tw}), {},
                StrategySet::of({Strategy::kOptimal}))
                .optimal();
  };
  const auto tie = optimal("4"), looser = optimal("4.001");
  ASSERT_TRUE(tie.as<GeneralIndirectOptimum>() && looser.as<GeneralIndirectOptimum>());
  EXPECT_EQ(tie.as<GeneralIndirectOptimum>()->result.structure, "max_acceleration_arc_coast");
  EXPECT_EQ(tie.as<GeneralIndirectOptimum>()->result.structure,
            looser.as<GeneralIndirectOptimum>()->result.structure);
  EXPECT_NEAR(tie.trajectory.apogee_m, looser.trajectory.apogee_m,
              1e-9 * looser.trajectory.apogee_m);
  EXPECT_LE(tie.loads.acceleration_m_s2.value, 4 * units::kStandardGravity * (1 + 1e-6));
  EXPECT_TRUE(tie.broken_limits.empty());
}

TEST(FlightLimits, TheMotorsBestTimeScaleUnderAnAccelerationLimit) {
  // The M1670 on a 5 kg rocket (configs/motor_m1670.json in sea-level air): faster burns load
  // more, so a limit below the best scale's peak moves the best scale up (slower) onto it.
  const std::string motor =
      std::string(APOGEE_SOURCE_DIR) + "/tests/data/motors/Cesaroni_M1670.eng";
  auto spec = [&](const std::string& limit) {
    return Spec::from_text(fmt::format(R"({{"vehicle": {{"dry_mass_kg": 5, "diameter_m": 0.102,
                 "drag_coefficient": 0.5 {}}}, "engine": {{"thrust_curve": "{}"}},
                 "atmosphere": {{"density_kg_m3": 1.225}}}})",
                                       limit, motor),
                           "limits test")
        .at(0)
        .spec;
  };
  const MotorResult free = *solve_case(spec("")).thrust_curve();
  const double a_best = free.best_loads.acceleration_m_s2.value / units::kStandardGravity;
  const double limit_g = 0.8 * a_best;
  const MotorResult lim =
      *solve_case(spec(fmt::format(R"(, "max_acceleration_g": {:.17g})", limit_g))).thrust_curve();
  EXPECT_EQ(lim.best_active_limit, "vehicle.max_acceleration_g");
  EXPECT_GT(lim.best_time_scale, free.best_time_scale);
  EXPECT_NEAR(lim.best_loads.acceleration_m_s2.value, limit_g * units::kStandardGravity,
              1e-6 * limit_g * units::kStandardGravity);
  EXPECT_LT(lim.best.trajectory.apogee_m, free.best.trajectory.apogee_m);
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

TEST(FlightLimits, OptimalProgramUnderMaxQAgainstTheConstrainedStructureSlow) {
  // The paper's model (constant air) at r = 6 with max-q below the impulse's speed: the optimal
  // structure is an impulse onto the limit speed v_l = sqrt(2 q_max / rho), the boundary arc at
  // v = v_l with thrust K v_l^2 + m g (so m(t) = (m_1 + K v_l^2 / g) exp(-g t / c) - K v_l^2 / g),
  // until the singular surface m g = K v^2 (1 + v / c) reaches v_l (m_j = K v_l^2 (1 + v_l / c)
  // / g), then the singular arc (GoddardArc) to burnout and the coast (Eqs. 14-16). That
  // solution, built here, against the direct method with the path constraint: the direct
  // method's programs are feasible, so they must fly below it, and come closer as N grows; the
  // direct program keeps max-q within 1e-5.
  const double q_max = 80000;
  const CaseSpec c = paper(6, {fmt::format("vehicle.max_dynamic_pressure_Pa={}", q_max)});
  const PaperModel m = c.paper_model();
  const double v_l = std::sqrt(2 * q_max / c.air_density_kg_m3);
  const double m_1 = m.m_o * std::exp(-v_l / m.v_j);  // the impulse
  const double kv2 = m.K * v_l * v_l;
  const double m_j = kv2 * (1 + v_l / m.v_j) / m.g;
  ASSERT_GT(m_1, m_j);
  ASSERT_GT(m_j, m.m_r);
  const double t_j = -m.v_j / m.g * std::log((m_j + kv2 / m.g) / (m_1 + kv2 / m.g));
  const double h_j = v_l * t_j;
  const GoddardArc arc(m, t_j, v_l, h_j);
  const double v_r =
      solve_bracketed([&](double v) { return arc.mass_at_velocity(v) - m.m_r; }, 1.0, v_l).root();
  const double h_r = arc.altitude_at_velocity(v_r);
  const double apogee = h_r + Coast(m.K / m.m_r, m.g, v_r).height();

  // The pipeline solves the same structure (solve_goddard_max_q): the same numbers.
  const CaseResult r = solve_case(c, {}, StrategySet::of({Strategy::kOptimal}));
  const OptimalProgram& o = *r.optimal();
  ASSERT_STREQ(method_id(o.solution), "semi_analytic_max_q");
  EXPECT_TRUE(o.as<GoddardMaxQ>()->has_arc);
  EXPECT_NEAR(o.trajectory.apogee_m, apogee, 1e-9 * apogee);
  EXPECT_NEAR(o.as<GoddardMaxQ>()->boundary_end_t, t_j, 1e-9 * t_j);
  EXPECT_NEAR(o.loads.dynamic_pressure_Pa.value, q_max, 1e-9 * q_max);
  EXPECT_TRUE(o.broken_limits.empty());
  // The direct method with the path constraint flies feasible programs: below the structure,
  // and closer to it as the segments are refined.
  const DirectProblem problem = general_direct_problem(flight_model(c), c);
  double previous_gap = std::numeric_limits<double>::infinity();
  for (int n : {12, 24, 48}) {
    DirectSettings settings = general_direct_settings();
    settings.segments = n;
    const double gap = apogee - solve_direct(problem, settings).flight.apogee_m;
    std::printf("max-q structure %.6f m, direct N = %d gap %.4f m\n", apogee, n, gap);
    EXPECT_GT(gap, -1e-6 * apogee) << n;
    EXPECT_LT(gap, previous_gap) << n;
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 2.5);  // measured: 15.9 m (N = 12), 2.55 m (24), 1.91 m (48)
  // The limit costs apogee against the unconstrained (semi-analytic) optimum.
  EXPECT_LT(apogee, solve_case(paper(6), {}, StrategySet::of({Strategy::kOptimal}))
                        .optimal()
                        ->trajectory.apogee_m);
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

TEST(FlightLimits, OptimalProgramWithinAnAccelerationLimitInStandardAirSlow) {
  // configs/us1976.json at r = 4 within 10 g, both methods: the indirect program reaches the
  // limit and keeps within it; the direct method (solver.optimal_method both: its check) with
  // the path constraint keeps within it (to 1e-5) too. Both fly below the unconstrained optimum
  // (208374 m, an impulse) and above the best constant flow and constant q within the same
  // limit (feasible programs of the same problem), and the direct one below the indirect one.
  const Spec s = Spec::from_file(
      std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json",
      {"vehicle.mass_ratio=4", "vehicle.max_acceleration_g=10", "solver.optimal_method=both"});
  const CaseResult r = solve_case(s.at(0).spec);
  const OptimalProgram& o = *r.optimal();
  ASSERT_STREQ(method_id(o.solution), "indirect") << o.fallback_reason.value_or("");
  ASSERT_TRUE(o.direct());
  EXPECT_TRUE(o.broken_limits.empty());
  const FlightLimits limits = flight_limits(s.at(0).spec);
  EXPECT_LE(*std::max_element(o.direct()->result.flight.segment_max_a_m_s2.begin(),
                              o.direct()->result.flight.segment_max_a_m_s2.end()),
            *limits.acceleration_m_s2 * (1 + 1e-5));
  const double direct = o.direct()->trajectory().apogee_m;
  EXPECT_LT(direct, o.trajectory.apogee_m);
  EXPECT_LT(o.trajectory.apogee_m, 208374.5);
  for (double apogee : {o.trajectory.apogee_m, direct}) {
    EXPECT_GT(apogee, r.constant_mdot()->trajectory.apogee_m);
    EXPECT_GT(apogee, r.constant_q()->trajectory.apogee_m);
  }
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

TEST(FlightLimits, IndirectMaxQStructureInConstantAirIsTheClosedForm) {
  // The indirect solver's max-q structure (impulse onto v_l, the boundary arc held by feedback
  // with rho_h = 0, the singular arc from S = 0, the coast) on the paper's rocket in constant
  // air, against the closed form (solve_goddard_max_q, itself checked against the structure
  // built by hand above): the apogee to 1e-9 (the integration runs at rtol 1e-10), the junction
  // time to 1e-7 (an event on S = 0 located on the dense output).
  const double q_max = 80000;
  const CaseSpec c = paper(6, {fmt::format("vehicle.max_dynamic_pressure_Pa={}", q_max)});
  const auto closed = solve_goddard_max_q(c.paper_model(), c.air_density_kg_m3, q_max);
  ASSERT_TRUE(closed && closed->has_arc);
  const IndirectResult r = solve_indirect(general_direct_problem(flight_model(c), c));
  ASSERT_EQ(r.structure, "impulse_max_q_arc_coast");
  EXPECT_TRUE(r.checks.satisfied) << r.checks.failure;
  EXPECT_NEAR(r.flight.apogee_m, closed->trajectory.apogee_m, 1e-9 * closed->trajectory.apogee_m);
  EXPECT_NEAR(r.phases[1].t_end, closed->boundary_end_t, 1e-7 * closed->boundary_end_t);
  EXPECT_NEAR(r.impulse_mass, closed->impulse_mass, 1e-12 * closed->impulse_mass);
  EXPECT_LT(r.checks.max_boundary_residual, 1e-8);
  EXPECT_LE(r.checks.max_dynamic_pressure_excess, 1e-8);
}

// configs/us1976.json with `sets`: the pipeline's optimal program is the indirect `structure`
// with its conditions met, each limit given reached (the boundary arcs hold it) and never
// passed. The direct method with the same path constraints flies feasible programs of the same
// problem: below the structure (to its integration error) and closer as N grows. SLSQP runs
// from the structure itself on N segments (infeasible: constant flow cannot hold q or the
// acceleration on a boundary arc), so a better program near it would be found: none is. The
// last gap must be below `last_gap`. The direct program's segments, named by what holds them
// (direct_arcs: the bound, an active limit, neither), give the same structure at every N.
void check_structure(const std::vector<std::string>& sets, const std::string& structure,
                     const std::vector<int>& segments, double last_gap) {
  const Spec s = Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json", sets);
  const CaseSpec& c = s.at(0).spec;
  const CaseResult r = solve_case(c, {}, StrategySet::of({Strategy::kOptimal}));
  const OptimalProgram& o = *r.optimal();
  ASSERT_STREQ(method_id(o.solution), "indirect") << o.fallback_reason.value_or("");
  const IndirectResult& ind = o.as<GeneralIndirectOptimum>()->result;
  EXPECT_EQ(ind.structure, structure);
  EXPECT_TRUE(ind.checks.satisfied) << ind.checks.failure;
  EXPECT_TRUE(o.broken_limits.empty());
  if (const auto q_max = c.max_dynamic_pressure_Pa) {
    EXPECT_LT(ind.checks.max_boundary_residual, 1e-6);
    EXPECT_LE(ind.checks.max_dynamic_pressure_excess, 1e-6);
    EXPECT_NEAR(o.loads.dynamic_pressure_Pa.value, *q_max, 1e-6 * *q_max);
  }
  if (const auto a_g = c.max_acceleration_g) {  // the thrust m a_max + D holds it exactly
    EXPECT_NEAR(o.loads.acceleration_m_s2.value / units::kStandardGravity, *a_g, 1e-9 * *a_g);
  }
  const double apogee = o.trajectory.apogee_m;
  EXPECT_LT(std::abs(o.apogee_error_estimate_m.value()), 1e-7 * apogee);
  const DirectProblem problem = general_direct_problem(flight_model(c), c);
  double previous_gap = std::numeric_limits<double>::infinity();
  for (int n : segments) {
    DirectSettings settings = general_direct_settings();
    settings.segments = n;
    const DirectResult d =
        solve_direct(problem, settings, indirect_warm_start(problem, {}, ind, n));
    const double gap = apogee - d.flight.apogee_m;
    std::printf("%s %.6f m, direct N = %d gap %.4f m, its arcs %s\n", structure.c_str(), apogee, n,
                gap, direct_structure(d.arcs).c_str());
    // The direct program's active bounds and limits name the same arcs, in the same order.
    EXPECT_EQ(direct_structure(d.arcs), structure) << n;
    EXPECT_GT(gap, -1e-6 * apogee) << n;
    EXPECT_LT(gap, previous_gap) << n;
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, last_gap);
}

TEST(FlightLimits, IndirectMaxQInStandardAirAgainstTheDirectMethodSlow) {
  // r = 4 within 50 kPa: impulse, max-q boundary arc (T = D + m g - m rho_h v^2 / (2 rho)),
  // singular arc, coast. Measured gaps: 8.75 m (N = 12), 1.98 m (24), 0.44 m (48). From the
  // default warm start (the launch model's unconstrained program) SLSQP stalls on local optima
  // instead: 16 m, 63 m and 26 m below.
  check_structure({"vehicle.mass_ratio=4", "vehicle.max_dynamic_pressure_Pa=50000"},
                  "impulse_max_q_arc_coast", {12, 24, 48}, 1.0);
}

TEST(FlightLimits, IndirectMaxQUnderAThrustBoundInStandardAirSlow) {
  // r = 6 within 50 kPa and 3 launch weights: full thrust onto the limit, the boundary arc
  // until holding q needs more than the bound, then full thrust to burnout and the coast (q
  // falls below the limit as the air thins); the conditions of the last full-thrust phase and
  // the coast are checked from the apogee backwards. Measured gaps: 55.1 m (N = 12), 14.9 m
  // (24), 4.28 m (48), second order in 1 / N.
  check_structure({"vehicle.mass_ratio=6", "vehicle.max_dynamic_pressure_Pa=50000",
                   "engine.max_thrust_to_weight=3"},
                  "full_thrust_max_q_full_thrust_coast", {12, 24, 48}, 5.0);
}

TEST(FlightLimits, IndirectAccelerationLimitInStandardAirSlow) {
  // r = 4 within 10 g: thrust m a_max + D (the mixed constraint's boundary, whose multiplier,
  // the switching function, enters the costates: docs/theory/limits.md Eq. L2) until the singular
  // surface, the singular arc until its thrust would pass the limit, the limit again to burnout,
  // the coast. Constant flow holds the acceleration limit at one point of a segment only (a
  // falling mass raises (T - D) / m along it), so the direct method loses to first order in
  // 1 / N on the limited phases. Measured gaps: 110.6 m (N = 12), 42.4 m (24), 28.1 m (48; not
  // run here: 50 s). The sharper check of this structure is the next test's.
  check_structure({"vehicle.mass_ratio=4", "vehicle.max_acceleration_g=10"},
                  "max_acceleration_arc_max_acceleration_coast", {12, 24}, 60.0);
}

TEST(FlightLimits, IndirectAccelerationLimitsArcExitIsTheBestExit) {
  // The arc's exit onto the acceleration limit comes from the costates (the switching function
  // 0 at burnout, integrated with Eq. L2's multiplier term). Independently: the apogee of the
  // same structure flown with the exit forced at t_e (settings.arc_exit_time), maximised over
  // t_e by Brent's method (Boost.Math; no costates). Both at rtol 1e-12 (at 1e-10 the forced
  // flights scatter by 5 mm, which hides the flat optimum). Measured: the exits 0.13 ms apart
  // (without the multiplier term the costates put the exit 0.09 s early, 2.4 cm of apogee lost: the
  // test fails). The apogee near the optimum is h* - 1/2 k (t_e - t*)^2 with k ~ 5.6 m/s^2 (from
  // exits 0.1 s off), so 5 ms costs 7e-5 m, 3e-10 of the apogee: below what the flights resolve;
  // tolerances 5 ms and 1e-9.
  const Spec s = Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json",
                                 {"vehicle.mass_ratio=4", "vehicle.max_acceleration_g=10"});
  const CaseSpec& c = s.at(0).spec;
  const DirectProblem problem = general_direct_problem(flight_model(c), c);
  IndirectSettings tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-10;
  const IndirectResult r = solve_indirect(problem, tight);
  ASSERT_EQ(r.structure, "max_acceleration_arc_max_acceleration_coast");
  ASSERT_TRUE(r.arc_exit_time);
  const double t_e = *r.arc_exit_time;
  auto apogee_at = [&](double te) {
    IndirectSettings forced = tight;
    forced.arc_exit_time = te;
    forced.check = false;
    return solve_indirect(problem, forced).flight.apogee_m;
  };
  const auto [best_te, minus_best] = boost::math::tools::brent_find_minima(
      [&](double te) { return -apogee_at(te); }, t_e - 0.5, t_e + 0.5, 30);
  std::printf("arc exit from the costates %.6f s, by Brent %.6f s; apogees %.6f, %.6f m\n", t_e,
              best_te, r.flight.apogee_m, -minus_best);
  EXPECT_NEAR(best_te, t_e, 5e-3);
  EXPECT_NEAR(r.flight.apogee_m, -minus_best, 1e-9 * r.flight.apogee_m);
}

TEST(FlightLimits, IndirectAccelerationAndMaxQLimitsInStandardAirSlow) {
  // r = 4 within 10 g and 50 kPa: the acceleration limit onto max-q, the max-q arc, the
  // singular arc, the acceleration limit to burnout, the coast. Measured gaps: 319.8 m (N = 12),
  // 131.3 m (24); first order in 1 / N as above.
  check_structure({"vehicle.mass_ratio=4", "vehicle.max_acceleration_g=10",
                   "vehicle.max_dynamic_pressure_Pa=50000"},
                  "max_acceleration_max_q_arc_max_acceleration_coast", {12, 24}, 200.0);
}

TEST(FlightLimits, AMaxQLimitThatDoesNotBindKeepsTheHoldsAndJumps) {
  // cd_mach_nozzle peaks at 162 kPa on its optimal program: within 200 kPa the limit does not
  // bind, and the program from the necessary conditions, its holds and jumps across the
  // Cd(Mach) kinks included, is the one without the limit (the same flight to the bit).
  auto solve = [](const std::vector<std::string>& sets) {
    const Spec s = Spec::from_file(
        std::string(APOGEE_SOURCE_DIR) + "/tests/regression/cd_mach_nozzle/spec.json", sets);
    const CaseSpec& c = s.at(0).spec;
    return solve_indirect(general_direct_problem(flight_model(c), c), indirect_settings(c));
  };
  const IndirectResult free = solve({}), limited = solve({"vehicle.max_dynamic_pressure_Pa=2e5"});
  ASSERT_TRUE(limited.checks.satisfied) << limited.checks.failure;
  EXPECT_EQ(limited.structure, free.structure);
  EXPECT_NE(limited.structure.find("mach_hold"), std::string::npos);
  EXPECT_EQ(limited.flight.apogee_m, free.flight.apogee_m);
  EXPECT_LE(limited.checks.max_dynamic_pressure_excess, 0.0);
}

TEST(FlightLimits, TheFallbackStartsFromTheFailedIndirectProgram) {
  // U.S. 1976 air, r = 4, 5 g: at 50 kPa the structure (a second boundary arc after a short
  // singular one) is not built, the indirect program passes the limit and the direct method
  // takes over from it. Its optimum can be no lower than that of a tighter limit (45 kPa) and
  // no higher than a looser one's (55 kPa), both from the necessary conditions. (From the launch
  // model's program SLSQP stopped at 197172.8 m, below the 45 kPa optimum of 197185.8 m.)
  auto optimal = [](const std::string& q_max) {
    const Spec s = Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json",
                                   {"vehicle.mass_ratio=4", "vehicle.max_acceleration_g=5",
                                    "vehicle.max_dynamic_pressure_Pa=" + q_max});
    return *solve_case(s.at(0).spec, {}, StrategySet::of({Strategy::kOptimal})).optimal();
  };
  const OptimalProgram tight = optimal("45000"), band = optimal("50000"), loose = optimal("55000");
  ASSERT_STREQ(method_id(tight.solution), "indirect");
  ASSERT_STREQ(method_id(loose.solution), "indirect");
  ASSERT_TRUE(band.direct() != nullptr);  // the shooting gives the result (test_switching_shooting)
  EXPECT_NE(band.fallback_reason.value_or("").find("dynamic pressure"), std::string::npos);
  const double direct = band.direct()->result.flight.apogee_m;
  std::printf("45 kPa %.3f m, 50 kPa (direct) %.3f m from %.3f m, 55 kPa %.3f m\n",
              tight.trajectory.apogee_m, direct, band.direct()->result.warm_start_apogee_m,
              loose.trajectory.apogee_m);
  EXPECT_GT(direct, tight.trajectory.apogee_m);
  EXPECT_LT(direct, loose.trajectory.apogee_m);
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

// The optimal program of `spec` and its flight's series (simulate).
struct OptimalRun {
  OptimalProgram program;
  TimeSeries series;
};
OptimalRun optimal_run(const CaseSpec& c) {
  const CaseResult r = solve_case(c, {}, StrategySet::of({Strategy::kOptimal}));
  return {*r.optimal(), make_case_solver(c)->simulate(Strategy::kOptimal, {}, 20).series};
}

// The same optimal program to the bit: method, structure, flight and series.
void expect_same_program(const OptimalRun& a, const OptimalRun& b, const std::string& what) {
  EXPECT_STREQ(method_id(a.program.solution), method_id(b.program.solution)) << what;
  EXPECT_EQ(a.program.trajectory.apogee_m, b.program.trajectory.apogee_m) << what;
  EXPECT_EQ(a.program.trajectory.burn_time_s, b.program.trajectory.burn_time_s) << what;
  EXPECT_EQ(a.program.trajectory.burnout_velocity_m_s, b.program.trajectory.burnout_velocity_m_s)
      << what;
  EXPECT_EQ(a.program.apogee_error_estimate_m.value_or(-1),
            b.program.apogee_error_estimate_m.value_or(-1))
      << what;
  EXPECT_EQ(a.program.fallback_reason.value_or(""), b.program.fallback_reason.value_or("")) << what;
  EXPECT_EQ(a.series.h_m, b.series.h_m) << what;
  EXPECT_EQ(a.series.thrust_N, b.series.thrust_N) << what;
  EXPECT_TRUE(b.program.broken_limits.empty()) << what;
}

Spec us1976(const std::vector<std::string>& sets) {
  return Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json", sets);
}

TEST(FlightLimits, AHugeAccelerationLimitLeavesTheUnconstrainedProgram) {
  // The unconstrained optimum of the paper's case at r = 4 and of configs/us1976.json at r = 4 is
  // an impulse. Within 1e300 g (or 1e100 g) the indirect solve failed on a non-finite state and
  // the direct method answered 40589.153 m against 40589.326 m (its error estimate -4.8e-6 m hid
  // the gap); within 1e300 launch weights of thrust the U.S. 1976 boost overflowed likewise
  // (208374.363 m for 208374.434 m). Such a limit is beyond the solvers' resolution (above
  // 1 / rtol weights): the program is the unconstrained one, to the bit, and breaks no limit. A
  // limit of 1e6 g binds: its boost costs 2.8 mm in the paper's case, and the limited program
  // flies lower.
  for (const char* set : {"vehicle.max_acceleration_g=1e300", "vehicle.max_acceleration_g=1e100",
                          "engine.max_thrust_to_weight=1e300"}) {
    const char* limit = set;
    expect_same_program(optimal_run(paper(4)), optimal_run(paper(4, {set})),
                        std::string("paper ") + limit);
    expect_same_program(optimal_run(us1976({"vehicle.mass_ratio=4"}).at(0).spec),
                        optimal_run(us1976({"vehicle.mass_ratio=4", set}).at(0).spec),
                        std::string("us1976 ") + limit);
  }
  const OptimalProgram free = *solve_case(paper(4)).optimal();
  const OptimalProgram bound = *solve_case(paper(4, {"vehicle.max_acceleration_g=1e6"})).optimal();
  EXPECT_STREQ(method_id(bound.solution), "indirect");
  EXPECT_LT(bound.trajectory.apogee_m, free.trajectory.apogee_m);
  EXPECT_GT(bound.trajectory.apogee_m, free.trajectory.apogee_m - 0.01);
}

TEST(FlightLimits, LimitsJustAboveTheUnconstrainedPeaksLeaveTheUnconstrainedProgram) {
  // Limits 2e-5 above the unconstrained program's peaks (above kLimitSlack: kept with margin)
  // cannot bind: the answer is that program to the bit. The paper's case at r = 6 within 5
  // launch weights (semi-analytic, 5.87 g at burnout: the limited indirect solve gave
  // 57654.54363063 m for 57654.54363076 m), and configs/us1976.json at r = 4 within 3 weights
  // (indirect) with an acceleration limit, a max-q limit and both. A limit 1e-3 below a peak
  // binds: the program changes and keeps it.
  auto above = [](const Peak& p, double factor, const char* key, double scale) {
    return fmt::format("{}={:.17g}", key, p.value * factor * scale);
  };
  const double g0 = units::kStandardGravity;
  const CaseSpec bounded = paper(6, {"engine.max_thrust_to_weight=5"});
  const OptimalRun free = optimal_run(bounded);
  ASSERT_STREQ(method_id(free.program.solution), "semi_analytic");
  const std::string a_set =
      above(free.program.loads.acceleration_m_s2, 1 + 2e-5, "vehicle.max_acceleration_g", 1 / g0);
  expect_same_program(free, optimal_run(paper(6, {"engine.max_thrust_to_weight=5", a_set})),
                      "paper " + a_set);
  const std::vector<std::string> us = {"vehicle.mass_ratio=4", "engine.max_thrust_to_weight=3"};
  const OptimalRun us_free = optimal_run(us1976(us).at(0).spec);
  ASSERT_STREQ(method_id(us_free.program.solution), "indirect");
  const std::string ua = above(us_free.program.loads.acceleration_m_s2, 1 + 2e-5,
                               "vehicle.max_acceleration_g", 1 / g0);
  const std::string uq = above(us_free.program.loads.dynamic_pressure_Pa, 1 + 2e-5,
                               "vehicle.max_dynamic_pressure_Pa", 1.0);
  for (const std::vector<std::string>& more :
       {std::vector<std::string>{ua}, std::vector<std::string>{uq},
        std::vector<std::string>{ua, uq}}) {
    std::vector<std::string> sets = us;
    sets.insert(sets.end(), more.begin(), more.end());
    expect_same_program(us_free, optimal_run(us1976(sets).at(0).spec), sets.back());
  }
  std::vector<std::string> tight = us;
  tight.push_back(above(us_free.program.loads.acceleration_m_s2, 1 - 1e-3,
                        "vehicle.max_acceleration_g", 1 / g0));
  const OptimalProgram bound = *solve_case(us1976(tight).at(0).spec).optimal();
  EXPECT_FALSE(bound.solved_without_path_limits);
  EXPECT_LT(bound.trajectory.apogee_m, us_free.program.trajectory.apogee_m);
  EXPECT_TRUE(bound.broken_limits.empty());
}

}  // namespace
}  // namespace apogee

// The optima under general models (src/case/general_optimum.cpp): the simple strategies'
// searches on the adaptive integrator (interior, above the paper's constant sea-level air, their
// failures named by cause) and the optimal program (optimize_general_direct and the indirect
// method): on configs/us1976.json it flies at least as high as both simple strategies, and on
// a spec whose models reduce to the paper's it matches the semi-analytic optimum (solve_goddard).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apogee/case/case_solver.hpp"
#include "apogee/case/general_optimum.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/paper/goddard.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/adaptive_flight.hpp"

namespace apogee {
namespace {

TEST(DirectGeneralSlow, Us1976OptimumBeatsTheSimpleStrategies) {
  const Spec spec = Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json",
                                    {"vehicle.mass_ratio=4", "solver.optimal_method=direct"});
  const CaseSpec c = spec.at(0).spec;
  const CaseResult g = solve_case(c);
  ASSERT_TRUE(g.optimal() && g.optimal()->direct());
  const GeneralDirectOptimum& o = *g.optimal()->direct();
  const double h_opt = o.result.flight.apogee_m;
  ASSERT_TRUE(std::isfinite(h_opt));
  EXPECT_GT(h_opt, 0.0);
  EXPECT_NEAR(o.result.flight.propellant_kg, c.launch_mass_kg - c.dry_mass_kg,
              1e-9 * c.launch_mass_kg);
  // Tolerance: the direct method's integration error (RK4 at the settings against twice the
  // steps), plus the simple strategies' own error estimates, plus 1 mm.
  for (const StrategyOptimum* s : {g.constant_q(), g.constant_mdot()}) {
    const double tol =
        std::abs(o.apogee_error_estimate_m) + std::abs(s->apogee_error_estimate_m) + 1e-3;
    EXPECT_GE(h_opt, s->trajectory.apogee_m - tol)
        << "direct " << h_opt << " m, simple " << s->trajectory.apogee_m << " m";
  }
  EXPECT_LT(std::abs(o.apogee_error_estimate_m), 0.1);
}

TEST(DirectGeneralSlow, ReducesToThePaperOptimum) {
  // An exponential atmosphere of scale height 1e12 m (the paper's constant g): over a flight of
  // tens of km rho changes by < 1e-7, so the general optimum (direct method) is the paper's
  // (solve_goddard of the sea-level model) within the direct method's discretisation gap at its
  // 12 segments: measured 4.3e-6 (r = 4) and 1.7e-5 (r = 8) of the apogee, between the paper
  // model's gaps at 8 and 16 segments (2.5e-5 and 1.2e-6 at r = 4, 1.0e-4 and 5.1e-6 at r = 8:
  // DirectOptimal.ConvergesToTheSemiAnalyticOptimumSlow). Allowed 5e-5, 3x the larger.
  for (const char* r : {"vehicle.mass_ratio=4", "vehicle.mass_ratio=8"}) {
    const CaseSpec paper = Spec::paper_default({r}).at(0).spec;
    const CaseSpec c =
        Spec::paper_default({r, "atmosphere.model=exponential", "atmosphere.scale_height_m=1e12"})
            .at(0)
            .spec;
    ASSERT_FALSE(c.is_paper_model());
    const GoddardResult exact = solve_goddard(paper.paper_model(), paper.max_thrust_N());
    const GeneralDirectOptimum o = optimize_general_direct(flight_model(c), c);
    EXPECT_NEAR(o.result.flight.apogee_m, exact.trajectory.apogee_m,
                5e-5 * exact.trajectory.apogee_m)
        << r;
  }
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

TEST(DirectGeneralSlow, IndirectOptimumAgreesWithTheDirectMethodInUs1976) {
  // solver.optimal_method = both: the indirect optimum with the direct method (12 segments) as
  // its check, unbounded and with the bound cutting the arc short (3 launch weights). The direct
  // program is a restriction of the continuous one: below the indirect optimum by its
  // discretisation gap (measured at N = 12: 1.1e-6 and 2.0e-6 of the apogee;
  // docs/theory/goddard.md: 4.3e-8 at N = 24, 5.4e-9 at N = 48 unbounded), never above it by more
  // than the two stated integration errors.
  for (const char* bound : {"vehicle.mass_ratio=4", "engine.max_thrust_to_weight=3"}) {
    const CaseSpec c =
        Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json",
                        {"vehicle.mass_ratio=4", "solver.optimal_method=both", bound})
            .at(0)
            .spec;
    const CaseResult r = solve_case(c);
    ASSERT_TRUE(r.optimal() && r.optimal()->as<GeneralIndirectOptimum>() && r.optimal()->direct())
        << bound;
    EXPECT_STREQ(method_id(r.optimal()->solution), "indirect");
    EXPECT_TRUE(r.optimal()->as<GeneralIndirectOptimum>()->result.checks.satisfied);
    const double h = r.optimal()->trajectory.apogee_m;
    const double gap = h - r.optimal()->direct()->result.flight.apogee_m;
    const double errors =
        3 * (std::abs(r.optimal()->as<GeneralIndirectOptimum>()->apogee_error_estimate_m) +
             std::abs(r.optimal()->direct()->apogee_error_estimate_m));
    EXPECT_GT(gap, -errors) << bound;
    EXPECT_LT(gap, 5e-6 * h) << bound;
  }
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

TEST(DirectGeneralSlow, MachHoldsOfACdMachTableAgreeWithTheDirectMethod) {
  // A Cd(Mach) table (tests/regression/cd_mach_nozzle: U.S. 1976, inverse-square gravity, a
  // nozzle; Cd 0.3, 0.35, 0.6, 0.4 at Mach 0, 0.8, 1.2, 3). At r = 4 the indirect program jumps
  // from the transonic arc across Mach 1.2, where the slope of Cd falls, and holds Mach 3, where
  // it rises from -0.11 to 0; at r = 6 it holds Mach 3 only (docs/theory/goddard.md, "Cd(Mach)
  // tables"). The direct method knows nothing of kinks, jumps or holds. At N = 12, 24 and 48
  // segments (warm-started next to the indirect program) it must stay below the indirect
  // optimum up to the integration errors, and approach it: measured at r = 4 2.1e-4, 2.5e-6,
  // 1.8e-7 of the apogee, at r = 6 2.7e-6, 1.3e-6, 9.9e-7 (the direct method's own gap at
  // N = 48: 2e-6 bounds it).
  const std::string spec =
      std::string(APOGEE_SOURCE_DIR) + "/tests/regression/cd_mach_nozzle/spec.json";
  for (const auto& [ratio, structure] :
       {std::pair<const char*, const char*>{"vehicle.mass_ratio=4",
                                            "impulse_arc_impulse_arc_mach_hold_arc_coast"},
        {"vehicle.mass_ratio=6", "impulse_arc_mach_hold_arc_coast"}}) {
    const CaseSpec c = Spec::from_file(spec, {ratio}).at(0).spec;
    const FlightModel model = flight_model(c);
    const GeneralIndirectOptimum ind = optimize_general_indirect(model, c);
    const IndirectResult& r = ind.result;
    ASSERT_TRUE(r.checks.satisfied) << ratio << ": " << r.checks.failure;
    EXPECT_EQ(r.structure, structure);
    EXPECT_LT(r.checks.max_mach_hold_residual, 1e-4);
    const double h = r.flight.apogee_m;
    const DirectProblem p = general_direct_problem(model, c);
    double previous_gap = std::numeric_limits<double>::infinity();
    for (int n : {12, 24, 48}) {
      DirectSettings ds = general_direct_settings();
      ds.segments = n;
      const DirectResult d =
          solve_direct(p, ds, indirect_warm_start(p, indirect_settings(c), r, n));
      const double gap = h - d.flight.apogee_m;
      const double errors = 3.0 * std::abs(ind.apogee_error_estimate_m) + 1e-9 * h;
      EXPECT_GT(gap, -errors) << ratio << ", N = " << n;
      EXPECT_LT(gap, previous_gap) << ratio << ", N = " << n;
      previous_gap = gap;
    }
    EXPECT_LT(previous_gap, 2e-6 * h) << ratio;
  }
}

TEST(DirectGeneralSlow, TheDirectMethodStandsInForALowerExtremalAcrossKinks) {
  // A table whose kinks give several extremals (found in a sweep of random tables): the only
  // program from the necessary conditions that flies (the impulse to Mach 5 and its hold,
  // 200393 m) satisfies them, but the direct method from the launch model's program flies
  // 293900 m. The case must report the direct method, and say why.
  std::ifstream in(std::string(APOGEE_SOURCE_DIR) + "/tests/regression/cd_mach_nozzle/spec.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["vehicle"]["diameter_m"] = 0.4;
  j["vehicle"]["drag_coefficient"] = {{"mach", {0, 1.2, 2, 4, 5}},
                                      {"cd", {0.241, 0.256, 0.362, 0.618, 0.239}}};
  const CaseSpec c = Spec::from_text(j.dump(), "extremals.json").at(0).spec;
  const FlightModel model = flight_model(c);
  const GeneralIndirectOptimum ind = optimize_general_indirect(model, c);
  ASSERT_TRUE(ind.result.checks.satisfied) << ind.result.checks.failure;
  const CaseResult r = solve_case(c);
  ASSERT_TRUE(r.optimal() && r.optimal()->direct());
  EXPECT_STREQ(method_id(r.optimal()->solution), "direct");
  EXPECT_GT(r.optimal()->trajectory.apogee_m, 1.2 * ind.result.flight.apogee_m);
  ASSERT_TRUE(r.optimal()->fallback_reason.has_value());
  EXPECT_NE(r.optimal()->fallback_reason->find("another extremal"), std::string::npos)
      << *r.optimal()->fallback_reason;
}

}  // namespace
}  // namespace apogee

namespace apogee {
namespace {

CaseSpec paper_case(double r) {
  return Spec::paper_default({fmt::format("vehicle.mass_ratio={}", r)}).at(0).spec;
}

// optimize on exponential and on us1976 + inverse-square specs: finite apogee, interior optimum,
// higher than with the paper's constant sea-level air.
void expect_good_optimum(const CaseSpec& c, const CaseSpec& paper) {
  const CaseResult g =
      solve_case(c, {}, StrategySet::of({Strategy::kConstantQ, Strategy::kConstantMdot}));
  const ConstantQOptimum pq = optimize_constant_q(paper.paper_model(), paper.solver);
  const ConstantFlowOptimum pf = optimize_constant_flow(paper.paper_model(), paper.solver);
  for (const StrategyOptimum* o : {g.constant_q(), g.constant_mdot()}) {
    const ScalarOptimum& search = o->search.result;
    EXPECT_TRUE(std::isfinite(o->trajectory.apogee_m));
    EXPECT_FALSE(search.on_bound())
        << search.x << " in [" << o->search.lo << ", " << o->search.hi << "]";
    EXPECT_TRUE(search.converged()) << search.status;
    EXPECT_LT(std::abs(o->apogee_error_estimate_m), 1.0);
    EXPECT_FALSE(o->constant_q_checks || o->approximate);  // the paper's checks do not apply
    // Interior: 5 % either side of the optimum flies lower.
    auto program = o == g.constant_q() ? BurnProgram::kConstantQ : BurnProgram::kConstantFlow;
    const FlightModel f = flight_model(c);
    for (double k : {0.95, 1.05}) {
      EXPECT_LT(fly_adaptive(f, program, k * o->decision, adaptive_settings(c)).apogee_m,
                o->trajectory.apogee_m);
    }
  }
  EXPECT_GT(g.constant_q()->trajectory.apogee_m, pq.trajectory.apogee_m);
  EXPECT_GT(g.constant_mdot()->trajectory.apogee_m, pf.trajectory.apogee_m);
}

TEST(GeneralOptimum, ExponentialAtmosphere) {
  const CaseSpec paper = paper_case(4);
  const CaseSpec c = Spec::paper_default({"vehicle.mass_ratio=4", "atmosphere.model=exponential",
                                          "atmosphere.scale_height_m=7200"})
                         .at(0)
                         .spec;
  ASSERT_FALSE(c.is_paper_model());
  expect_good_optimum(c, paper);
}

TEST(GeneralOptimum, Us1976WithInverseSquareGravitySlow) {
  const Spec spec = Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json");
  ASSERT_EQ(spec.case_count(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    expect_good_optimum(spec.at(i).spec, paper_case(4.0 + 2.0 * static_cast<double>(i)));
  }
}

// The message of the strategy's failure on configs/us1976.json at r = 4 with `sets`.
std::string failure_of(const std::vector<std::string>& sets, Strategy which) {
  std::vector<std::string> all = {"vehicle.mass_ratio=4"};
  all.insert(all.end(), sets.begin(), sets.end());
  const Spec s = Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/us1976.json", all);
  try {
    const CaseResult r = solve_case(s.at(0).spec, {}, StrategySet::of({which}));
    const StrategyOutcome* o = r[which];
    if (o && o->status() == StrategyStatus::kFailed)
      return o->error();
  } catch (const PhysicsError& e) {
    return e.what();
  }
  return "no failure";
}

TEST(GeneralOptimum, FailuresNameTheirCause) {
  // Without drag, constant q (T = m g + K q^2) holds the thrust at the weight: the cause is the
  // missing drag, not "a thrust at lift-off equal to the weight". A nozzle designed for 1e-12
  // atm gives a negative thrust at the launch pressure: said so, in every strategy, not as
  // search bounds "[-4.4e7, -8.9e11]" or a Goddard problem's negative v_j.
  const std::string no_drag = failure_of({"vehicle.drag_coefficient=0"}, Strategy::kConstantQ);
  EXPECT_NE(no_drag.find("constant q needs drag"), std::string::npos) << no_drag;
  EXPECT_EQ(no_drag.find("equal to the weight"), std::string::npos) << no_drag;
  for (Strategy which : {Strategy::kConstantQ, Strategy::kConstantMdot, Strategy::kOptimal}) {
    const std::string nozzle = failure_of({"engine.exit_pressure_atm=1e-12"}, which);
    EXPECT_NE(nozzle.find("the thrust per unit mass flow at the launch pressure 101325 Pa is "
                          "-32020008682"),
              std::string::npos)
        << nozzle;
    EXPECT_NE(nozzle.find("raise engine.exit_pressure_atm"), std::string::npos) << nozzle;
  }
}

}  // namespace
}  // namespace apogee

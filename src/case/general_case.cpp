// The case pipeline for every model other than the paper's (docs/reference/models.md): the
// adaptive integrator for the simple strategies, the direct method for the optimal program.

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "apogee/case/general_optimum.hpp"
#include "apogee/core/error.hpp"
#include "apogee/core/overloaded.hpp"
#include "apogee/models/liftoff.hpp"
#include "apogee/solvers/adaptive_flight.hpp"
#include "paper_case.hpp"
#include "slack_limits.hpp"

namespace apogee {
namespace {

// A tolerance as written in the docs: "1e-6", not fmt's "1e-06".
std::string tolerance_text(double x) {
  std::string t = fmt::format("{}", x);
  for (const char* padded : {"e-0", "e+0"}) {
    if (const auto at = t.find(padded); at != std::string::npos)
      t.erase(at + 2, 1);
  }
  return t;
}

// How far (relative) the direct method may fly above a converged shooting solution that still
// gives the result: the direct method holds the max-q and acceleration limits at its RK4 nodes
// only, and passing them between nodes lifted it 3e-6 of the apogee above the shooting's
// feasible optimum (cd_mach_nozzle within 3 weights and 100 kPa: q 2.6e-4 above the limit).
constexpr double kShootingMargin = 1e-5;

// meta.solver.optimal of the indirect method.
constexpr const char* kIndirectMethodText =
    "Goddard problem from the necessary conditions (docs/theory/goddard.md, \"General models\"): "
    "an "
    "impulse, or full thrust when engine.max_thrust_to_weight bounds it, onto the singular "
    "surface S(h, v, m) = 0, the singular arc with the mass flow that holds dS/dt = 0, full "
    "thrust from where the bound cuts the arc short (the exit at which the switching function "
    "returns to 0 at burnout) to burnout, then the coast; under vehicle.max_dynamic_pressure_Pa "
    "the boundary arc that holds q on the limit where the boost would pass it, under "
    "vehicle.max_acceleration_g full thrust capped at m a_max + D (docs/theory/limits.md section "
    "3); "
    "Boost.Odeint runge_kutta_dopri5 at "
    "solver.rtol and solver.atol_m, switches by TOMS 748 on the dense output; the conditions "
    "checked along the costates (optimal.conditions); across the kinks of a Cd(Mach) table "
    "the Mach number held where the slope of Cd rises and an impulse across where it falls "
    "(docs/theory/goddard.md, \"Cd(Mach) tables\"), the direct method run beside it as a check "
    "that "
    "gives the result where it flies higher; where they fail (optimal.indirect_failure), "
    "Newton's method on the switching times of the structure the direct method finds "
    "(optimal.method shooting, optimal.newton; docs/theory/goddard.md, \"Shooting on the switching "
    "times\"), else the direct method";

// meta.solver.optimal: the direct method and the settings it runs with.
std::string direct_method_text(const DirectSettings& s) {
  return fmt::format(
      "Goddard problem, direct method (docs/theory/goddard.md): N = {} segments of constant mass "
      "flow "
      "and free duration, fixed-step RK4 (>= {} burn steps, then {} coast steps in the "
      "velocity), NLopt LD_SLSQP with central-difference gradients (xtol_rel {}, ftol_rel {}, at "
      "most {} flights), warm start from the semi-analytic optimum of the model frozen at "
      "launch (as the fallback of an indirect program that fails its conditions: from that "
      "program); thrust bound engine.max_thrust_to_weight as the mass flow T_max / c(0) "
      "(unbounded when absent)",
      s.segments, s.min_burn_steps, s.coast_steps, tolerance_text(s.xtol_rel),
      tolerance_text(s.ftol_rel), s.max_evaluations);
}

}  // namespace

const FlightWords kVerticalFlightWords = {
    .motion =
        "vertical ascent; m dv/dt = mdot c(p_a(h)) - K(h, v) v |v| - m g(h) with K = Cd(M) "
        "rho(h) S / 2 (Eq. 1a with altitude-dependent air, gravity, exhaust velocity and Cd)",
    .constant_q =
        "constant q as a throttle law: thrust = m g(h) + K(h, v) q^2, mass flow = thrust / c(h)",
    .integrator =
        "trajectories from Boost.Odeint's controlled Dormand-Prince 5(4) with dense output, "
        "tolerances solver.rtol and solver.atol_m; burnout (m = m_r) and apogee (v = 0) located "
        "on the dense output by TOMS 748",
    .last =
        "the paper's closed-form, approximate and implicit solvers and the Eq. 19 roots are "
        "not applicable; the coast ends at apogee; the fall is not modelled",
};

std::vector<std::string> general_model_assumptions(const FlightModel& model, const CaseSpec& spec,
                                                   const FlightWords& words) {
  const ModelSpec& m = spec.models;
  std::vector<std::string> a = {words.motion};
  for (const auto& line : model.description())
    a.push_back(line);
  switch (m.atmosphere) {
    case AtmosphereModel::kExponential:
      a.emplace_back(
          "exponential atmosphere: density and pressure fall as exp(-h / H), isothermal at the "
          "launch temperature");
      break;
    case AtmosphereModel::kUs1976:
      a.emplace_back(
          "U.S. Standard Atmosphere 1976: layer equations to 86 km, its Table I log-linearly "
          "interpolated above; the launch altitude shifts h");
      break;
    case AtmosphereModel::kConstant:
      a.emplace_back("air of constant density, pressure and temperature along the whole flight");
      break;
  }
  if (m.gravity == GravityModel::kInverseSquare)
    a.emplace_back("inverse-square gravity: g_s (R / (R + z_launch + h))^2");
  if (m.exit_pressure_Pa) {
    a.emplace_back(
        "nozzle of design exit pressure: thrust per unit mass flow v_e + (p_e - p_a) / (rho_e "
        "v_e), exit state isentropic from the chamber; for constant q as a throttle law the "
        "chamber and exit states are held at their design values (only the throat area "
        "changes)");
  }
  if (!m.cd_mach.empty())
    a.emplace_back(
        "Cd(Mach): linear in Mach between the table's rows, held at the end values outside");
  a.insert(a.end(), {
                        words.constant_q,
                        "derived values (jet_velocity_m_s, drag_constant_kg_m, air_density_kg_m3) "
                        "are at launch",
                        words.integrator,
                        "apogee_error_estimate_m: the apogee minus that of a run at tolerances / "
                        "100",
                        words.last,
                    });
  return a;
}

StrategyOptimum from_general(const GeneralStrategyOptimum& g) {
  StrategyOptimum s;
  s.decision = g.search.x;
  s.trajectory = g.trajectory;
  s.apogee_error_estimate_m = g.apogee_error_estimate_m;
  s.search = {g.search, g.lo, g.hi};
  return s;
}

std::string optimal_method_text(OptimalMethod method, const std::string& exact) {
  std::string direct = direct_method_text(general_direct_settings());
  switch (method) {
    case OptimalMethod::kDirect:
      return direct;
    case OptimalMethod::kBoth:
      return exact + "; checked by the " + direct + " (optimal.direct_check)";
    case OptimalMethod::kIndirect:
      break;
  }
  return exact;
}

GeneralCaseSolver::GeneralCaseSolver(const CaseSpec& spec)
    : CaseSolver(spec), model_(flight_model(spec)) {}

StrategyOptimum GeneralCaseSolver::simple_optimum(BurnProgram program,
                                                  const SearchBounds& bounds) const {
  StrategyOptimum r = from_general(optimize_general(model_, program, spec_, bounds));
  apply_limits(r, model_, program, spec_);
  return r;
}

StrategyOutcome GeneralCaseSolver::constant_q(const SearchBounds& bounds) const {
  return {Strategy::kConstantQ, simple_optimum(BurnProgram::kConstantQ, bounds)};
}

StrategyOutcome GeneralCaseSolver::constant_mdot(const SearchBounds& bounds) const {
  StrategyOptimum r = simple_optimum(BurnProgram::kConstantFlow, bounds);
  const PaperModel launch = model_.at_launch();
  r.thrust_to_weight_at_launch = r.decision * launch.v_j / (launch.m_o * launch.g);
  return {Strategy::kConstantMdot, std::move(r)};
}

StrategyOutcome GeneralCaseSolver::optimal(const SearchBounds& /*bounds: none*/) const {
  OptimalProgram o = optimal_program();
  Simulation sim;
  optimal_series(o, model_, spec_, sim);
  fill_derived_columns(model_, sim.series);
  attach_optimal_loads(o, sim.series, spec_);
  return {Strategy::kOptimal, std::move(o)};
}

OptimalProgram GeneralCaseSolver::optimal_program() const {
  // Path limits the unconstrained program keeps with margin do not bind (slack_limits.hpp).
  if (std::optional<OptimalProgram> free = optimal_within_slack_limits(
          spec_, [this](const CaseSpec& s) { return numerical_optimal_program(model_, s); },
          [this](const OptimalProgram& p, const CaseSpec& s) {
            Simulation sim;
            optimal_series(p, model_, s, sim);
            fill_derived_columns(model_, sim.series);
            return loads_of(sim.series);
          }))
    return std::move(*free);
  return numerical_optimal_program(model_, spec_);
}

namespace {

// True unless the direct method flies above `apogee_m` by more than three times both error
// estimates and `margin` of the apogee.
bool flies_no_lower(double apogee_m, double error_estimate_m, const GeneralDirectOptimum& direct,
                    double margin) {
  const double above = direct.result.flight.apogee_m - apogee_m;
  return above <= 3.0 * (std::abs(error_estimate_m) + std::abs(direct.apogee_error_estimate_m)) +
                      margin * apogee_m;
}

// Where the direct method would give the result, shooting on the switching times of its
// structure (and of the failed indirect program's) makes that structure exact
// (docs/theory/goddard.md, "Shooting on the switching times"). It stands in where it converges and
// flies no lower than the direct method, to both error estimates and kShootingMargin.
std::optional<GeneralShootingOptimum> shooting_result(const FlightModel& model,
                                                      const CaseSpec& spec,
                                                      const GeneralDirectOptimum& direct,
                                                      const IndirectResult* failed) {
  std::optional<GeneralShootingOptimum> shot =
      optimize_general_shooting(model, spec, direct, failed);
  if (shot && flies_no_lower(shot->result.program.flight.apogee_m, shot->apogee_error_estimate_m,
                             direct, kShootingMargin))
    return shot;
  return std::nullopt;
}

// The methods' runs before one of them gives the result.
struct NumericalRuns {
  std::optional<GeneralIndirectOptimum> indirect;
  std::optional<GeneralDirectOptimum> direct;
  std::optional<GeneralShootingOptimum> shooting;
  std::optional<std::string> fallback_reason;
  std::optional<IndirectResult> failed;  // an indirect program that fails its conditions
  std::vector<DirectSegment> warm_start;
};

// The indirect solve: its optimum where the conditions hold, else the failed program (the
// direct method's start) or the reason it failed.
void run_indirect(NumericalRuns& runs, const FlightModel& model, const CaseSpec& spec) {
  try {
    GeneralIndirectOptimum ind = optimize_general_indirect(model, spec);
    if (ind.result.checks.satisfied) {
      runs.indirect = std::move(ind);
      return;
    }
    runs.fallback_reason = "the necessary conditions do not hold: " + ind.result.checks.failure;
    // The direct method starts from the failed program, not from the launch model's: SLSQP
    // then finds the optimum next to it instead of a local one far below.
    const DirectProblem problem = general_direct_problem(model, spec);
    runs.warm_start = indirect_warm_start(problem, indirect_settings(spec), ind.result,
                                          general_direct_settings().segments);
    runs.failed = std::move(ind.result);
  } catch (const LiftoffError&) {
    throw;  // the direct method would fail the same way
  } catch (const PhysicsError& e) {
    runs.fallback_reason = std::string("the indirect solve failed: ") + e.what();
  }
}

// Across Cd(Mach) kinks the extremals are many (docs/theory/goddard.md, "Cd(Mach) tables") and the
// one the conditions give need not be the optimum: the direct method (from the launch model's
// program) stands in for it where it flies higher than both errors allow.
void check_across_kinks(NumericalRuns& runs) {
  const double h = runs.indirect->result.flight.apogee_m;
  const double above = runs.direct->result.flight.apogee_m - h;
  if (!flies_no_lower(h, runs.indirect->apogee_error_estimate_m, *runs.direct, 1e-9)) {
    runs.fallback_reason = fmt::format(
        "the necessary conditions hold on {} ({} m), but the direct method flies {:.6g} m "
        "higher: another extremal across the Cd(Mach) kinks",
        runs.indirect->result.structure, h, above);
    runs.indirect.reset();
  }
}

// The program of the method that gives the result, the direct method beside it as its check.
OptimalProgram program_of(NumericalRuns runs, double dry_mass_kg) {
  auto from = [&](auto solution) {
    const Trajectory t = solution.trajectory();
    const double error = solution.apogee_error_estimate_m;
    OptimalProgram o{std::move(solution)};
    o.trajectory = t;
    o.apogee_error_estimate_m = error;
    o.fallback_reason = std::move(runs.fallback_reason);
    o.dry_mass_kg = dry_mass_kg;
    return o;
  };
  if (runs.indirect || runs.shooting) {
    OptimalProgram o =
        runs.indirect ? from(std::move(*runs.indirect)) : from(std::move(*runs.shooting));
    o.direct_check = std::move(runs.direct);
    return o;
  }
  return from(std::move(*runs.direct));
}

}  // namespace

OptimalProgram numerical_optimal_program(const FlightModel& model, const CaseSpec& spec) {
  const OptimalMethod method = spec.models.optimal_method;
  NumericalRuns runs;
  if (method != OptimalMethod::kDirect)
    run_indirect(runs, model, spec);
  const bool kinked = !model.drag->kinks().empty();
  if (method != OptimalMethod::kIndirect || !runs.indirect || kinked)
    runs.direct = optimize_general_direct(model, spec, runs.warm_start);
  if (runs.indirect && kinked)
    check_across_kinks(runs);
  if (!runs.indirect && method != OptimalMethod::kDirect)
    runs.shooting =
        shooting_result(model, spec, *runs.direct, runs.failed ? &*runs.failed : nullptr);
  return program_of(std::move(runs), model.m_r);
}

namespace {

// The rows of a sampled program: its phases' samples and the impulse's propellant.
template <class Sample>
void push_samples(const std::vector<Sample>& samples, TimeSeries& out, TimeSeries::Extra& impulse) {
  for (const Sample& s : samples) {
    out.push(to_string(s.phase), s.t, s.m, s.mass_flow, s.thrust, s.v, s.h);
    impulse.values.push_back(s.impulse_mass);
  }
}

}  // namespace

void optimal_series(const OptimalProgram& o, const FlightModel& model, const CaseSpec& spec,
                    Simulation& sim) {
  // The problem the program was solved as (the limits that do not bind left out).
  const CaseSpec solved = o.solved_without_path_limits ? without_path_limits(spec) : spec;
  TimeSeries::Extra impulse{"impulse_propellant_kg", {}};
  sim.summaries.emplace_back(method_id(o.solution), o.trajectory);
  const DirectProblem problem = general_direct_problem(model, solved);
  IndirectSettings settings = indirect_settings(solved);
  settings.check = false;
  std::vector<IndirectSample> indirect_samples;  // the accepted steps, events included
  std::vector<GoddardSample> direct_samples;     // RK4 steps (the coast integrated in v)
  std::visit(
      Overloaded{
          [&](const GeneralIndirectOptimum& ind) {
            settings.arc_exit_time = ind.result.arc_exit_time;
            solve_indirect(problem, settings, &indirect_samples);
          },
          [&](const GeneralShootingOptimum& shot) {
            fly_structure(problem, settings, shot.result.structure, &indirect_samples);
          },
          [&](const GeneralDirectOptimum& d) {
            fly_program(problem, d.result.program, d.settings, &direct_samples);
          },
          [](const GoddardResult&) { throw std::logic_error("closed forms: sample_goddard"); },
          [](const GoddardMaxQ&) { throw std::logic_error("closed forms: sample_goddard_max_q"); }},
      o.solution);
  push_samples(indirect_samples, sim.series, impulse);
  push_samples(direct_samples, sim.series, impulse);
  sim.series.extras = {std::move(impulse)};
}

FamilyFlight GeneralCaseSolver::fly(Strategy strategy, double decision) const {
  switch (strategy) {
    case Strategy::kConstantQ:
    case Strategy::kConstantMdot:
      return fly_family(
          model_,
          strategy == Strategy::kConstantQ ? BurnProgram::kConstantQ : BurnProgram::kConstantFlow,
          decision, adaptive_settings(spec_));
    case Strategy::kThrustCurve:
      return fly_motor_case(spec_, decision);
    case Strategy::kOptimal:
      break;
  }
  throw_not_one_parameter(strategy);
}

Simulation GeneralCaseSolver::simulate(
    Strategy strategy, std::optional<double> decision,
    int /*coast_points: the integrator's steps are the rows*/) const {
  if (strategy == Strategy::kThrustCurve)
    return simulate_motor(spec_, decision);
  Simulation sim;
  TimeSeries& out = sim.series;
  if (strategy == Strategy::kOptimal) {
    sim.optimal = optimal_program();
    optimal_series(*sim.optimal, model_, spec_, sim);
    fill_derived_columns(model_, out);
  } else {
    const BurnProgram program = family_program(strategy);
    const double x = decision ? *decision : optimum_decision(strategy);
    (strategy == Strategy::kConstantQ ? sim.q_m_s : sim.mass_flow_kg_s) = x;
    std::vector<FlightSample> samples;
    sim.summaries.emplace_back(
        "adaptive", fly_adaptive(model_, program, x, adaptive_settings(spec_), &samples));
    out = series_of(model_, samples);  // derived columns filled in
  }
  sim.models = model_.description();
  return sim;
}

Curve GeneralCaseSolver::curve(Strategy strategy, const std::vector<double>& phis) const {
  const BurnProgram program = family_program(strategy);
  const FamilyTrajectory fly = [&](double x, const AdaptiveSettings& settings) {
    return fly_adaptive(model_, program, x, settings);
  };
  return family_curve(program, optimize_general(model_, program, spec_), fly,
                      adaptive_settings(spec_), phis);
}

SolverDescription GeneralCaseSolver::describe() const {
  SolverDescription d;
  d.methods = {
      {"search", "NLopt LN_BOBYQA on ln(x), bounded, objective: the adaptive apogee"},
      {"integrator",
       fmt::format("Boost.Odeint runge_kutta_dopri5, controlled, dense output, rtol {} atol {}",
                   spec_.models.rtol, spec_.models.atol)},
      {"events", "TOMS 748 (Boost.Math) on the dense-output interpolant"},
      {"root_finder", kNotApplicable},
      {"implicit_scheme", kNotApplicable},
      {strategy_id(Strategy::kOptimal),
       optimal_method_text(spec_.models.optimal_method, kIndirectMethodText)},
  };
  d.assumptions = general_model_assumptions(model_, spec_);
  d.models = model_.description();
  if (spec_.motor)
    d.methods.emplace_back(strategy_id(Strategy::kThrustCurve), kMotorMethodText);
  return d;
}

}  // namespace apogee

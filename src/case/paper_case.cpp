// The case pipeline for the paper's model (constant air, gravity, jet velocity and Cd): the
// closed forms, the implicit scheme, the Eq. 19 roots and the semi-analytic Goddard optimum.

#include "paper_case.hpp"
#include "slack_limits.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/paper/coast.hpp"
#include "apogee/paper/constant_flow.hpp"
#include "apogee/paper/constant_q.hpp"
#include "apogee/paper/implicit_scheme.hpp"
#include "apogee/paper/stationarity.hpp"

namespace apogee {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kPointsPerGoddardPhase = 101;  //!< samples per burn phase of the optimal program

StrategyOptimum from_paper(const ConstantQOptimum& q) {
  StrategyOptimum s;
  s.decision = q.search.x;
  s.trajectory = q.trajectory;
  s.apogee_error_estimate_m = q.quadrature_error.error;
  s.search = {q.search, q.q_lo, q.q_hi};
  s.constant_q_checks = ConstantQChecks{q.root, q.root_trajectory, q.implicit, q.implicit_error};
  return s;
}

StrategyOptimum from_paper(const ConstantFlowOptimum& f) {
  StrategyOptimum s;
  s.decision = f.search.x;
  s.trajectory = f.trajectory;
  s.apogee_error_estimate_m = f.implicit_error.error;
  s.apogee_extrapolated_m = f.implicit_error.extrapolated;
  s.search = {f.search, f.mass_flow_lo, f.mass_flow_hi};
  s.approximate =
      ApproximateFlowCheck{f.approximate_unavailable, f.approximate_root, f.approximate_mass_flow,
                           f.approximate, f.flown_at_approximate};
  return s;
}

// The implicit-scheme mass flow whose burnout velocity is v (v_r grows with the flow), or
// nothing when v lies outside what the flows in [lo, hi] reach.
std::optional<double> mass_flow_for_implicit_burnout(const PaperModel& model, int N, double v,
                                                     double lo, double hi) {
  auto f = [&](double mdot) {
    return constant_flow_implicit_trajectory(model, mdot, N).burnout_velocity_m_s - v;
  };
  return bracketed_root(f, lo, hi);
}

// The coast after a burn, at common times: a solution that has reached its apogee is held there.
struct CoastColumn {
  Trajectory t;
  Coast coast;
  double velocity(double tau) const { return tau >= t.coast_time_s ? 0.0 : coast.velocity(tau); }
  double altitude(double tau) const {
    return t.burnout_altitude_m +
           (tau >= t.coast_time_s ? t.coast_altitude_m : coast.height_at(tau));
  }
};

// The assumptions every output of the paper's model states (docs/reference/outputs.md,
// "Assumptions").
std::vector<std::string> model_assumptions() {
  const PaperDefaults defaults;
  return {
      "vertical ascent; air of constant density and constant gravity along the whole flight "
      "(the paper's model, Eq. 1a)",
      fmt::format("jet velocity: calorically perfect gas expanded isentropically from the "
                  "chamber to the ambient pressure (ideal, fully expanded nozzle); gamma and gas "
                  "constant as in meta.resolved_spec (defaults {} and {} J/(kg K), not given by "
                  "the paper)",
                  defaults.gamma, defaults.jet_gas_constant_J_kgK),
      "thrust = mass flow x jet velocity; air density from the ideal-gas law",
      "constant q: closed form Eqs. 5-9 with the exact v_r = q tanh(L_r/2); h_r by 20-node "
      "Gauss-Legendre quadrature (the paper uses Simpson's rule)",
      "constant mass flow: numerical optimum from the implicit scheme Eq. 17 (drag term read as "
      "K (v^k)^2); approximate model Eqs. 10-13 with q_r, q_o of Eq. 11b read as the uncorrected "
      "(phi = 1) values and a_r = phi_r in Eq. 13",
      "coast: closed form Eqs. 14-16; the fall after apogee is not modelled",
      "Eq. 19 roots use the corrected derivatives (Eqs. 21, 23b, 24, 26a, 26b, 27 as in "
      "docs/theory/derivation.md section 14)",
      "apogee_error_estimate_m: Richardson estimate from N and N/2 intervals (implicit scheme) or "
      "the 20-node quadrature against the 30-node one (constant q)",
  };
}

// Samples per burn phase of the semi-analytic program for its loads. After an impulse the
// loads are the dynamic pressure and the Mach number (thrust and acceleration are the
// impulse's), and both fall along the arc as v does (dv/dt < 0 on the singular arc,
// docs/theory/goddard.md "Thrust along the arc"): the arc's first sample holds both peaks and its
// length is its ends', so the ends are all the loads need.
int loads_points_per_phase(const OptimalProgram& o) {
  const auto* g = o.as<GoddardResult>();
  const bool after_impulse = g && !g->max_thrust;
  return after_impulse ? 2 : kLoadsPointsPerPhase;
}

}  // namespace

// The loads of a burn without limits, at the nodes of the implicit scheme (Eq. 17, N =
// solver.intervals) that gives the reported constant-flow trajectory: in constant air the
// dynamic pressure, the Mach number and the deceleration fall through the coast, so the burn's
// nodes hold every peak.
template <class Program>
FlightLoads PaperCaseSolver::implicit_loads(const Program& program,
                                            const FlightModel& flight) const {
  ImplicitSeries nodes;
  integrate_implicit(model_, program, spec_.solver.intervals, &nodes);
  return implicit_loads(nodes, flight);
}

FlightLoads PaperCaseSolver::implicit_loads(const ImplicitSeries& nodes,
                                            const FlightModel& flight) const {
  // The derived columns at each node, their peaks taken as they come (no series kept). The
  // paper's air and Cd are the same along the flight (CaseSpec::is_paper_model): looked up once.
  const AirState air = flight.atmosphere->at(0.0);
  const double drag_constant = flight.drag_constant(air, 0.0);
  PeakTracker thrust, acceleration, dynamic_pressure, mach;
  for (std::size_t n = 0; n < nodes.t.size(); ++n) {
    const double t = nodes.t[n], thrust_N = nodes.mass_flow[n] * model_.v_j;
    const DerivedColumns d = derived_columns(air, drag_constant, nodes.m[n], thrust_N, nodes.v[n]);
    thrust.add(t, thrust_N);
    acceleration.add(t, d.a_m_s2);
    dynamic_pressure.add(t, d.dynamic_pressure_Pa);
    mach.add(t, d.mach);
  }
  FlightLoads l;
  l.thrust_N = thrust.peak();
  l.acceleration_m_s2 = acceleration.peak();
  l.dynamic_pressure_Pa = dynamic_pressure.peak();
  l.mach = mach.peak();
  l.shortest_phase_s = nodes.t.back() - nodes.t.front();  // one phase, the burn
  return l;
}

PaperCaseSolver::PaperCaseSolver(const CaseSpec& spec)
    : CaseSolver(spec), model_(spec.paper_model()) {
  check_model(model_);
}

StrategyOutcome PaperCaseSolver::constant_q(const SearchBounds& bounds) const {
  const FlightModel flight = flight_model(spec_);  // the loads and the limits
  const ConstantQOptimum q = optimize_constant_q(model_, spec_.solver, bounds);
  StrategyOptimum r = from_paper(q);
  if (flight_limits(spec_).any())
    apply_limits(r, flight, BurnProgram::kConstantQ, spec_);
  else
    r.loads = implicit_loads(q.implicit_nodes, flight);  // the check's nodes
  return {Strategy::kConstantQ, std::move(r)};
}

StrategyOutcome PaperCaseSolver::constant_mdot(const SearchBounds& bounds) const {
  const FlightModel flight = flight_model(spec_);
  const ConstantFlowOptimum f = optimize_constant_flow(model_, spec_.solver, bounds);
  StrategyOptimum r = from_paper(f);
  if (flight_limits(spec_).any())
    apply_limits(r, flight, BurnProgram::kConstantFlow, spec_);
  else
    r.loads = implicit_loads(f.implicit_nodes, flight);  // the search's nodes
  r.thrust_to_weight_at_launch = r.decision * model_.v_j / (model_.m_o * model_.g);
  return {Strategy::kConstantMdot, std::move(r)};
}

StrategyOutcome PaperCaseSolver::optimal(const SearchBounds& /*bounds: none*/) const {
  OptimalProgram o = optimal_program();
  TimeSeries series = optimal_simulation(o, kLoadsCoastPoints, loads_points_per_phase(o)).series;
  fill_derived_columns(flight_model(spec_), series);
  attach_optimal_loads(o, series, spec_);
  return {Strategy::kOptimal, std::move(o)};
}

// The semi-analytic optimum is the indirect solution in closed form; solver.optimal_method
// "direct" replaces it by the direct method, "both" adds the direct method as a check.
OptimalProgram PaperCaseSolver::optimal_program() const {
  // Path limits the unconstrained program keeps with margin do not bind (slack_limits.hpp).
  if (std::optional<OptimalProgram> free = optimal_within_slack_limits(
          spec_, [](const CaseSpec& s) { return PaperCaseSolver(s).optimal_program(); },
          [](const OptimalProgram& p, const CaseSpec& s) {
            TimeSeries series =
                PaperCaseSolver(s)
                    .optimal_simulation(p, kLoadsCoastPoints, loads_points_per_phase(p))
                    .series;
            fill_derived_columns(flight_model(s), series);
            return loads_of(series);
          }))
    return std::move(*free);
  const OptimalMethod method = spec_.models.optimal_method;
  auto closed_form = [&](OptimalSolution solution, const Trajectory& trajectory) {
    OptimalProgram o{std::move(solution)};
    o.dry_mass_kg = model_.m_r;
    o.trajectory = trajectory;
    if (method == OptimalMethod::kBoth)  // with the limits as path constraints
      o.direct_check = optimize_general_direct(flight_model(spec_), spec_);
    return o;
  };
  if (spec_.max_dynamic_pressure_Pa && !flight_limits(spec_).acceleration_m_s2 &&
      !spec_.max_thrust_N() && method != OptimalMethod::kDirect) {
    // Max-q alone in constant air: the constrained structure in closed form.
    if (auto q =
            solve_goddard_max_q(model_, spec_.air_density_kg_m3, *spec_.max_dynamic_pressure_Pa))
      return closed_form(*q, q->trajectory);
    const GoddardResult g = solve_goddard(model_);  // the limit does not bind
    return closed_form(g, g.trajectory);
  }
  if (has_path_limits(spec_) || method == OptimalMethod::kDirect) {
    // An acceleration limit, or max-q beside a thrust bound: the numerical methods (the
    // indirect one with the limits' arcs, docs/theory/limits.md §3) on the flight model.
    OptimalProgram numerical = numerical_optimal_program(flight_model(spec_), spec_);
    numerical.dry_mass_kg = model_.m_r;
    return numerical;
  }
  const GoddardResult g = solve_goddard(model_, spec_.max_thrust_N());
  return closed_form(g, g.trajectory);
}

Simulation PaperCaseSolver::simulate(Strategy strategy, std::optional<double> decision,
                                     int coast_points) const {
  if (strategy == Strategy::kThrustCurve)
    return simulate_motor(spec_, decision);
  Simulation sim = strategy == Strategy::kOptimal ? simulate_optimal(coast_points)
                                                  : simulate_burn(strategy, decision, coast_points);
  fill_derived_columns(flight_model(spec_), sim.series);  // only simulate needs the model
  return sim;
}

FamilyFlight PaperCaseSolver::fly(Strategy strategy, double decision) const {
  const SolverSettings& s = spec_.solver;
  switch (strategy) {
    case Strategy::kConstantQ:
      return {constant_q_trajectory(model_, decision),
              implicit_loads(ConstantQBurn(model_, decision), flight_model(spec_)), std::nullopt};
    case Strategy::kConstantMdot:
      return {constant_flow_implicit_trajectory(model_, decision, s.intervals),
              implicit_loads(ConstantFlowProgram(model_, decision), flight_model(spec_)),
              std::nullopt};
    case Strategy::kThrustCurve:
      return fly_motor_case(spec_, decision);
    case Strategy::kOptimal:
      break;
  }
  throw_not_one_parameter(strategy);
}

Simulation PaperCaseSolver::simulate_burn(Strategy strategy, std::optional<double> decision,
                                          int coast_points) const {
  const SolverSettings& s = spec_.solver;
  const int N = s.intervals;
  Simulation sim;
  ImplicitSeries nodes;
  std::function<double(double)> v_model, h_model;
  std::optional<ApproximateConstantFlowBurn> approx;
  std::optional<ConstantQBurn> cq;
  std::optional<Trajectory> reference;
  std::string name;
  BurnoutState implicit_burnout{};
  if (strategy == Strategy::kConstantQ) {
    name = "closed_form";
    const double q = decision ? *decision : optimum_decision(strategy);
    sim.q_m_s = q;
    cq.emplace(model_, q);
    implicit_burnout = integrate_implicit(model_, *cq, N, &nodes);
    reference = with_coast(model_, cq->burnout());
    v_model = [&](double t) { return cq->velocity(t); };
    h_model = [&](double t) { return cq->altitude(t); };
  } else {
    name = "approximate";
    const double mdot = decision ? *decision : optimum_decision(strategy);
    sim.mass_flow_kg_s = mdot;
    implicit_burnout = integrate_implicit(model_, ConstantFlowProgram(model_, mdot), N, &nodes);
    try {
      approx.emplace(model_, mdot, s.correction);
      reference = with_coast(model_, approx->burnout());
      v_model = [&](double t) { return approx->velocity(t); };
      h_model = [&](double t) { return approx->altitude(t); };
    } catch (const PhysicsError&) {
      // The approximate model does not apply (e.g. thrust-to-weight too low): implicit only.
    }
  }
  const Trajectory implicit = with_coast(model_, implicit_burnout);
  sim.summaries.emplace_back("implicit", implicit);
  if (reference)
    sim.summaries.emplace_back(name, *reference);
  TimeSeries& out = sim.series;
  TimeSeries::Extra v_ref{fmt::format("v_{}_m_s", name), {}};
  TimeSeries::Extra h_ref{fmt::format("h_{}_m", name), {}};
  for (std::size_t n = 0; n < nodes.t.size(); ++n) {
    const double t = nodes.t[n];
    out.push("burn", t, nodes.m[n], nodes.mass_flow[n], nodes.mass_flow[n] * model_.v_j, nodes.v[n],
             nodes.h[n]);
    v_ref.values.push_back(reference ? v_model(t) : kNaN);
    h_ref.values.push_back(reference ? h_model(t) : kNaN);
  }
  // Coast: common times after burnout for both solutions (Eqs. 14-16).
  const CoastColumn coast_i{implicit, Coast(model_.k_r(), model_.g, implicit.burnout_velocity_m_s)};
  std::optional<CoastColumn> coast_m;
  if (reference)
    coast_m.emplace(
        CoastColumn{*reference, Coast(model_.k_r(), model_.g, reference->burnout_velocity_m_s)});
  const double T = std::max(implicit.coast_time_s, reference ? reference->coast_time_s : 0.0);
  for (int k = 1; k <= coast_points; ++k) {
    const double tau = T * k / coast_points;
    out.push("coast", implicit.burn_time_s + tau, model_.m_r, 0.0, 0.0, coast_i.velocity(tau),
             coast_i.altitude(tau));
    v_ref.values.push_back(coast_m ? coast_m->velocity(tau) : kNaN);
    h_ref.values.push_back(coast_m ? coast_m->altitude(tau) : kNaN);
  }
  out.extras = {std::move(v_ref), std::move(h_ref)};
  return sim;
}

Simulation PaperCaseSolver::simulate_optimal(int coast_points) const {
  return optimal_simulation(optimal_program(), coast_points, kPointsPerGoddardPhase);
}

Simulation PaperCaseSolver::optimal_simulation(OptimalProgram o, int coast_points,
                                               int phase_points) const {
  Simulation sim;
  sim.optimal = std::move(o);
  if (const auto* q = sim.optimal->as<GoddardMaxQ>()) {
    sim.summaries.emplace_back("semi_analytic_max_q", q->trajectory);
    TimeSeries::Extra impulse{"impulse_propellant_kg", {}};
    for (const GoddardSample& s : sample_goddard_max_q(model_, *q, phase_points, coast_points)) {
      sim.series.push(to_string(s.phase), s.t, s.m, s.mass_flow, s.thrust, s.v, s.h);
      impulse.values.push_back(s.impulse_mass);
    }
    sim.series.extras = {std::move(impulse)};
    return sim;
  }
  const auto* closed_form = sim.optimal->as<GoddardResult>();
  if (!closed_form) {  // the numerical methods (limits, solver.optimal_method "direct")
    const FlightModel flight = flight_model(spec_);
    optimal_series(*sim.optimal, flight, spec_, sim);
    fill_derived_columns(flight, sim.series);
    return sim;
  }
  const GoddardResult& g = *closed_form;
  sim.summaries.emplace_back("semi_analytic", g.trajectory);
  TimeSeries& out = sim.series;
  TimeSeries::Extra impulse{"impulse_propellant_kg", {}};
  for (const GoddardSample& s : sample_goddard(model_, g, phase_points, false)) {
    out.push(to_string(s.phase), s.t, s.m, s.mass_flow, s.thrust, s.v, s.h);
    impulse.values.push_back(s.impulse_mass);
  }
  // The coast at coast_points samples after burnout, up to the apogee (Eqs. 14-16).
  const BurnoutState& b = g.burnout;
  const Coast coast(model_.k_r(), model_.g, b.v_r);
  const double tau_a = coast.time_to_apogee();
  for (int i = 1; i <= coast_points; ++i) {
    const double tau = tau_a * i / coast_points;
    const bool last = i == coast_points;
    out.push("coast", b.t_r + tau, model_.m_r, 0.0, 0.0, last ? 0.0 : coast.velocity(tau),
             b.h_r + (last ? coast.height() : coast.height_at(tau)));
    impulse.values.push_back(0.0);
  }
  out.extras = {std::move(impulse)};
  return sim;
}

Curve PaperCaseSolver::curve(Strategy strategy, const std::vector<double>& phis) const {
  const SolverSettings& s = spec_.solver;
  Curve c;
  if (strategy == Strategy::kConstantQ) {
    c.optimum = optimize_constant_q(model_, s).search.x;  // Eq. 30: phi = (q - q_opt)/q_opt
    for (double phi : phis) {
      const double q = decision_at_phi(c.optimum, phi);
      const Trajectory t = constant_q_trajectory(model_, q);
      c.points.push_back({phi, q, t.burnout_velocity_m_s, t.apogee_m, std::nullopt});
    }
    return c;
  }
  // Eq. 31: phi = (v_r - v_r,opt)/v_r,opt on the implicit-scheme trajectories; the approximate
  // model's apogee at the same phi about its own optimum stands beside it.
  const ConstantFlowOptimum best = optimize_constant_flow(model_, s);
  c.optimum = best.trajectory.burnout_velocity_m_s;
  for (double phi : phis) {
    const double v = c.optimum * (1.0 + phi / 100.0);
    const auto mdot = mass_flow_for_implicit_burnout(model_, s.intervals, v, best.mass_flow_lo,
                                                     best.mass_flow_hi);
    CurvePoint p{phi, std::nullopt, std::nullopt, std::nullopt, std::nullopt};
    if (mdot) {
      const Trajectory t = constant_flow_implicit_trajectory(model_, *mdot, s.intervals);
      p.decision = *mdot;
      p.burnout_velocity_m_s = t.burnout_velocity_m_s;
      p.apogee_m = t.apogee_m;
    }
    if (!best.approximate_unavailable) {
      try {
        p.approximate_apogee_m = approximate_flow_apogee(
            model_, best.approximate_root.x * (1.0 + phi / 100.0), s.correction);
      } catch (const PhysicsError&) {
        // below the approximate model's domain: left empty
      }
    }
    c.points.push_back(p);
  }
  return c;
}

SolverDescription PaperCaseSolver::describe() const {
  SolverDescription d;
  d.methods = {
      {"search",
       "NLopt LD_LBFGS on ln(x), bounded, with the slope: Eq. 19 (constant q) and the implicit "
       "scheme's exact derivative (constant flow)"},
      {"root_finder", "TOMS 748 (Boost.Math) on the Eq. 19 derivative"},
      {"implicit_scheme", "Eq. 17, N = solver.intervals equal steps"},
      {"quadrature", "Gauss-Legendre, 20 nodes (Boost.Math); error estimate against 30 nodes"},
      {strategy_id(Strategy::kOptimal),
       optimal_method_text(
           spec_.models.optimal_method,
           "Goddard problem, semi-analytic (docs/theory/goddard.md): impulse or full thrust onto "
           "the "
           "singular arc m g = K v^2 (1 + v/v_j), the arc in closed form, coast Eqs. 14-16; "
           "thrust bound engine.max_thrust_to_weight (unbounded when absent)")},
  };
  d.assumptions = model_assumptions();
  if (spec_.motor)
    d.methods.emplace_back(strategy_id(Strategy::kThrustCurve), kMotorMethodText);
  return d;
}

}  // namespace apogee

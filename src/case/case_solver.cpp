// The one place that chooses the solvers of a case, and what every pipeline shares.

#include "apogee/case/case_solver.hpp"

#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <variant>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"
#include "apogee/core/roots.hpp"
#include "paper_case.hpp"

namespace apogee {

std::unique_ptr<CaseSolver> make_case_solver(const CaseSpec& spec) {
  if (spec.launch.in_plane()) {
    return std::make_unique<PlaneCaseSolver>(spec);
  }
  if (spec.is_paper_model()) {
    return std::make_unique<PaperCaseSolver>(spec);
  }
  return std::make_unique<GeneralCaseSolver>(spec);
}

CaseResult solve_case(const CaseSpec& spec, const SearchBounds& bounds,
                      const StrategySet& selection, bool fail_fast) {
  return make_case_solver(spec)->optimize(bounds, selection, fail_fast);
}

CaseResult CaseSolver::optimize(const SearchBounds& bounds, const StrategySet& selection,
                                bool fail_fast) const {
  CaseResult r;
  for (const Strategy s : selection.list()) {
    const StrategyInfo& row = info(s);
    if (row.needs_motor && !spec_.motor)
      continue;
    auto& slot = r.outcomes[static_cast<std::size_t>(s)];
    try {
      slot = (this->*row.solve)(bounds);
    } catch (...) {
      if (fail_fast)
        throw;
      slot = StrategyOutcome{s, case_failure_message()};  // SpecError, UsageError: rethrown
    }
    slot->strategy = s;
  }
  r.models = models();
  r.launch_altitude_m = spec_.launch_altitude_m();
  return r;
}

double CaseSolver::optimum_decision(Strategy strategy) const {
  const StrategyOutcome o = (this->*info(strategy).solve)(SearchBounds{});
  if (const auto* error = std::get_if<std::string>(&o.value))
    throw PhysicsError(*error);
  if (const auto* s = o.as<StrategyOptimum>()) {
    if (s->infeasible())  // its decision is the unconstrained one, which breaks a limit
      throw PhysicsError(fmt::format("{}: {}", info(strategy).title, s->limited->infeasible));
    return s->decision;
  }
  throw std::invalid_argument(
      fmt::format("optimum_decision: {} has no one-parameter decision", info(strategy).title));
}

StrategyOutcome CaseSolver::thrust_curve(const SearchBounds& /*bounds: the motor's own*/) const {
  return {Strategy::kThrustCurve, optimize_motor(spec_)};
}

DerivedColumns derived_columns(const FlightModel& model, bool on_pad, double mass_kg,
                               double thrust_N, double v_m_s, double h_m) {
  const AirState air = model.atmosphere->at(
      std::clamp(h_m, model.atmosphere->min_altitude_m(), model.atmosphere->max_altitude_m()));
  DerivedColumns d =
      derived_columns(air, model.drag_constant(air, v_m_s), mass_kg, thrust_N, v_m_s);
  // On the pad the pad's reaction m g - T adds to the thrust, so the accelerometer reads g.
  if (on_pad)
    d.a_m_s2 = model.gravity->at(h_m);
  return d;
}

void fill_derived_columns(const FlightModel& model, TimeSeries& s) {
  const LoadKinks kinks = load_kinks(model);
  s.kinks.mach = kinks.mach;
  s.kinks.altitude_m = kinks.altitude_m;
  const std::size_t n = s.size();
  s.a_m_s2.resize(n);
  s.mach.resize(n);
  s.dynamic_pressure_Pa.resize(n);
  s.drag_N.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const DerivedColumns d = derived_columns(model, s.phase[i] == "pad", s.mass_kg[i],
                                             s.thrust_N[i], s.v_m_s[i], s.h_m[i]);
    s.a_m_s2[i] = d.a_m_s2;
    s.mach[i] = d.mach;
    s.dynamic_pressure_Pa[i] = d.dynamic_pressure_Pa;
    s.drag_N[i] = d.drag_N;
  }
}

TimeSeries series_of(const FlightModel& model, const std::vector<FlightSample>& samples) {
  TimeSeries out;
  for (const FlightSample& s : samples)
    out.push(s.phase, s.t_s, s.m_kg, s.mass_flow_kg_s, s.thrust_N, s.v_m_s, s.h_m);
  fill_derived_columns(model, out);
  return out;
}

FamilyFlight fly_family(const FlightModel& model, BurnProgram program, double x,
                        const AdaptiveSettings& settings) {
  std::vector<FlightSample> samples;
  FamilyFlight f;
  f.trajectory = fly_adaptive(model, program, x, settings, &samples);
  f.loads = loads_of(series_of(model, samples));
  return f;
}

void apply_limits(StrategyOptimum& s, const FlightModel& model, BurnProgram program,
                  const CaseSpec& spec) {
  apply_limits(
      s,
      [&](double x, const AdaptiveSettings& settings) {
        return fly_family(model, program, x, settings);
      },
      program, spec);
}

void apply_limits(StrategyOptimum& s, const FamilyFlyer& fly_at, BurnProgram program,
                  const CaseSpec& spec) {
  const AdaptiveSettings settings = adaptive_settings(spec);
  const FlightLimits limits = flight_limits(spec);
  auto fly = [&](double x) { return fly_at(x, settings); };
  if (!limits.any()) {
    try {
      FamilyFlight f = fly(s.decision);
      s.loads = f.loads;
      s.plane = f.plane;
    } catch (const PhysicsError&) {
      // Without limits the loads are a report only: a flight the adaptive integrator cannot
      // fly (extreme specs the closed forms still solve) leaves them unknown (null).
    }
    return;
  }
  const bool cq = program == BurnProgram::kConstantQ;
  s.limited = limited_optimum(fly, s.decision, s.search.lo, true, limits,
                              cq ? "constant q" : "constant-flow");
  s.loads = s.limited->flight.loads;
  s.plane = s.limited->flight.plane;  // at the decision reported (an infeasible one shows none)
  s.broken_limits = broken_limits(s.loads, limits);
  if (s.limited->active.empty() || !s.limited->infeasible.empty())
    return;
  s.decision = s.limited->decision;
  s.trajectory = s.limited->flight.trajectory;
  s.apogee_error_estimate_m =
      s.trajectory.apogee_m - fly_at(s.decision, refined(settings)).trajectory.apogee_m;
  s.apogee_extrapolated_m.reset();
}

void attach_optimal_loads(OptimalProgram& o, const TimeSeries& series, const CaseSpec& spec) {
  o.loads = loads_of(series);
  const FlightLimits limits = flight_limits(spec);
  o.broken_limits = broken_limits(o.loads, limits);
  o.active_limits = reached_limits(o.loads, limits);
}

void throw_not_one_parameter(Strategy strategy) {
  std::vector<Strategy> one_parameter;
  for (const StrategyInfo& row : kStrategies) {
    if (row.decision != DecisionKind::kNone)
      one_parameter.push_back(row.strategy);
  }
  throw UsageError(fmt::format("{} is no one-parameter burn: only {} fly at a given decision",
                               info(strategy).cli_name, cli_names(one_parameter)));
}

void check_model(const PaperModel& m) {
  if (!(std::isfinite(m.m_o) && std::isfinite(m.m_r) && std::isfinite(m.v_j) &&
        std::isfinite(m.K) && std::isfinite(m.g) && m.m_o > m.m_r && m.v_j > 0.0)) {
    throw PhysicsError(
        fmt::format("the derived model is not finite (m_o = {}, m_r = {}, v_j = {}, K = {})",
                    quantity_text(m.m_o, "kg"), quantity_text(m.m_r, "kg"),
                    quantity_text(m.v_j, "m/s"), quantity_text(m.K, "kg/m")));
  }
}

BurnProgram family_program(Strategy strategy) {
  return strategy == Strategy::kConstantQ ? BurnProgram::kConstantQ : BurnProgram::kConstantFlow;
}

double decision_at_phi(double optimum, double phi_percent) {
  const double x = optimum * (1.0 + phi_percent / 100.0);
  if (!(x > 0.0)) {
    throw UsageError(fmt::format("--phi {}: q must stay > 0 (phi > -100 %)", phi_percent));
  }
  return x;
}

std::optional<double> bracketed_root(const std::function<double(double)>& f, double lo, double hi) {
  const double f_lo = f(lo);
  const double f_hi = f(hi);
  if (bracket_problem(lo, hi, f_lo, f_hi)) {
    return std::nullopt;
  }
  return solve_bracketed(f, lo, hi, f_lo, f_hi).root();
}

std::string case_failure_message() {
  try {
    throw;
  } catch (const SpecError&) {
    throw;
  } catch (const UsageError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  }
}

void rethrow_for_case(std::size_t index) {
  throw PhysicsError(fmt::format("case {}: {}", index, case_failure_message()));
}

}  // namespace apogee

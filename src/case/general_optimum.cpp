// The optimum burns of a case under a general flight model (general_optimum.hpp): the
// searches on constant flow and constant q, and the optimal program by the indirect, shooting
// and direct methods.

#include "apogee/case/general_optimum.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>

#include <fmt/format.h>

#include "apogee/case/flight_limits.hpp"
#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"
#include "apogee/models/liftoff.hpp"

namespace apogee {

AdaptiveSettings adaptive_settings(const CaseSpec& spec) {
  AdaptiveSettings s;
  s.rtol = spec.models.rtol;
  s.atol = spec.models.atol;
  return s;
}

std::pair<double, double> general_q_bounds(const FlightModel& model) {
  return default_q_bounds(model.at_launch());
}

std::pair<double, double> general_mass_flow_bounds(const FlightModel& model) {
  const double liftoff = liftoff_mass_flow(model.at_launch());
  return {kGeneralMassFlowLower * liftoff, kGeneralMassFlowUpper * liftoff};
}

AdaptiveSettings refined(const AdaptiveSettings& s) {
  AdaptiveSettings fine = s;
  fine.rtol = std::max(s.rtol / 100.0, 1e-15);
  fine.atol = s.atol / 100.0;
  return fine;
}

ScalarOptimum maximize_flight_apogee(const std::function<double(double)>& apogee_m, double lo,
                                     double hi, double x0, const SearchSettings& settings) {
  // A parameter whose rocket cannot lift off, or falls back during the burn, scores 0 m (below
  // every flight), so the search moves away from it; any other failure is an error. The first other
  // failure is kept, so that the case fails with its own message rather than NLopt's.
  std::exception_ptr failure;
  auto objective = [&](double x) {
    try {
      return apogee_m(x);
    } catch (const LiftoffError&) {
      return 0.0;
    } catch (const FallBackError&) {
      return 0.0;
    } catch (...) {
      if (!failure)
        failure = std::current_exception();
      throw;
    }
  };
  ScalarOptimum best;
  try {
    best = maximize_bounded(objective, lo, hi, x0, settings);
  } catch (...) {
    if (failure)
      std::rethrow_exception(failure);
    throw;
  }
  if (failure)
    std::rethrow_exception(failure);
  return best;
}

namespace {

// Constant q throttles to T = m g + K q^2: its excess thrust over the weight is the drag it is
// named after. Where that excess is nothing at lift-off, or lost below the weight's round-off
// (no air, no Cd at Mach 0, a near-vacuum), no q of the search climbs, and the flights fail as
// "thrust at lift-off equal to the weight" or "falls back": the cause is the missing drag.
void throw_if_no_drag_to_climb(const FlightModel& model, double q, double q_hi) {
  const AirState air = model.atmosphere->at(0.0);
  const double K = model.drag_constant(air, 0.0), weight = model.m_o * model.gravity->at(0.0);
  if (K * q_hi * q_hi > 1e-9 * weight)
    return;
  throw PhysicsError(fmt::format(
      "constant q needs drag: its thrust m g + K q^2 exceeds the weight by the drag constant at "
      "lift-off, K = Cd(0) rho S / 2 = {:.3g} kg/m (Cd(0) {:.3g}, air {:.3g} kg/m^3), only {:.3g} "
      "N at q = {:.6g} m/s ({:.3g} N at the search's largest q) against a weight of {:.6g} N, so "
      "no q climbs; without drag the best burn is an impulse (the optimal program)",
      K, model.drag->at(0.0), air.density_kg_m3, K * q * q, q, K * q_hi * q_hi, weight));
}

}  // namespace

GeneralStrategyOptimum optimize_general(const FlightModel& model, BurnProgram program,
                                        const CaseSpec& spec, const SearchBounds& bounds) {
  return optimize_family(model, program, spec, bounds,
                         [&](double x, const AdaptiveSettings& settings) {
                           return fly_adaptive(model, program, x, settings);
                         });
}

GeneralStrategyOptimum optimize_family(const FlightModel& model, BurnProgram program,
                                       const CaseSpec& spec, const SearchBounds& bounds,
                                       const FamilyTrajectory& fly) {
  const bool cq = program == BurnProgram::kConstantQ;
  auto [lo, hi] = cq ? general_q_bounds(model) : general_mass_flow_bounds(model);
  if (cq) {
    lo = bounds.q_lo.value_or(lo);
    hi = bounds.q_hi.value_or(hi);
  } else {
    lo = bounds.mass_flow_lo.value_or(lo);
    hi = bounds.mass_flow_hi.value_or(hi);
  }
  if (!(lo > 0.0 && hi > lo && std::isfinite(hi))) {
    throw PhysicsError(fmt::format("{} bounds must satisfy 0 < low < high, got [{}, {}]",
                                   cq ? "q" : "mass flow", value_text(lo), value_text(hi)));
  }
  const AdaptiveSettings settings = adaptive_settings(spec);
  // The start: the paper's optimum for the model frozen at launch, when it can be computed.
  double x0 = 0.0;
  try {
    const PaperModel p = model.at_launch();
    x0 = cq ? optimize_constant_q(p, spec.solver).search.x
            : optimize_constant_flow(p, spec.solver).search.x;
  } catch (const std::exception&) {
    x0 = std::sqrt(lo * hi);  // the geometric mean of the bounds
  }
  GeneralStrategyOptimum r;
  r.lo = lo;
  r.hi = hi;
  r.search = maximize_flight_apogee([&](double x) { return fly(x, settings).apogee_m; }, lo, hi,
                                    std::clamp(x0, lo, hi), spec.solver.search);
  try {
    r.trajectory = fly(r.search.x, settings);
  } catch (const PhysicsError& e) {
    if (cq)
      throw_if_no_drag_to_climb(model, r.search.x, hi);
    throw;
  }
  r.apogee_error_estimate_m = r.trajectory.apogee_m - fly(r.search.x, refined(settings)).apogee_m;
  return r;
}

namespace {

// A flight of the direct or indirect method as a Trajectory.
Trajectory trajectory_of(const DirectFlight& f) {
  Trajectory t;
  t.burn_time_s = f.burn_time_s;
  t.burnout_velocity_m_s = f.burnout_velocity_m_s;
  t.burnout_altitude_m = f.burnout_altitude_m;
  t.coast_altitude_m = f.apogee_m - f.burnout_altitude_m;
  t.coast_time_s = f.coast_time_s;
  t.apogee_m = f.apogee_m;
  return t;
}

}  // namespace

Trajectory GeneralDirectOptimum::trajectory() const {
  return trajectory_of(result.flight);
}

Trajectory GeneralIndirectOptimum::trajectory() const {
  return trajectory_of(result.flight);
}

namespace {

// The same solve at tolerances / 100, without the checks (the error estimates).
IndirectSettings refined(const IndirectSettings& s) {
  IndirectSettings fine = s;
  fine.rtol = std::max(s.rtol / 100.0, 1e-15);
  fine.atol = s.atol / 100.0;
  fine.check = false;
  return fine;
}

}  // namespace

IndirectSettings indirect_settings(const CaseSpec& spec) {
  IndirectSettings s;
  s.rtol = spec.models.rtol;
  s.atol = spec.models.atol;
  return s;
}

GeneralIndirectOptimum optimize_general_indirect(const FlightModel& model, const CaseSpec& spec) {
  GeneralIndirectOptimum o;
  o.max_thrust = spec.max_thrust_N();
  const DirectProblem problem = general_direct_problem(model, spec);
  o.max_mass_flow = problem.max_mass_flow;
  const IndirectSettings settings = indirect_settings(spec);
  o.result = solve_indirect(problem, settings);
  // The same program (arc exit held) flown at tolerances / 100, without the checks.
  IndirectSettings fine = refined(settings);
  fine.arc_exit_time = o.result.arc_exit_time;
  o.apogee_error_estimate_m =
      o.result.flight.apogee_m - solve_indirect(problem, fine).flight.apogee_m;
  return o;
}

Trajectory GeneralShootingOptimum::trajectory() const {
  return trajectory_of(result.program.flight);
}

namespace {

// The starts of the shooting: the direct solution's structure, and the failed indirect
// program's where it has no jump; a start that cannot be built is left out.
std::vector<std::pair<std::string, ProgramStructure>> shooting_starts(
    const DirectProblem& problem, const GeneralDirectOptimum& direct,
    const IndirectResult* failed) {
  std::vector<std::pair<std::string, ProgramStructure>> starts;
  try {
    starts.emplace_back("direct", structure_from_direct(problem, direct.result, direct.settings));
  } catch (const PhysicsError&) {
    // a direct program that burns nothing
  }
  if (failed != nullptr) {
    if (std::optional<ProgramStructure> s = structure_of(*failed))
      starts.emplace_back("indirect", std::move(*s));
  }
  return starts;
}

}  // namespace

std::optional<GeneralShootingOptimum> optimize_general_shooting(const FlightModel& model,
                                                                const CaseSpec& spec,
                                                                const GeneralDirectOptimum& direct,
                                                                const IndirectResult* failed) {
  const DirectProblem problem = general_direct_problem(model, spec);
  const IndirectSettings settings = indirect_settings(spec);
  std::optional<GeneralShootingOptimum> best;
  // A start that cannot be flown or does not fit the problem (std::invalid_argument: e.g. a
  // segment direct_arcs names an impulse under an acceleration limit) is passed over, and so is
  // a solution whose error estimate cannot be flown: the direct method answers.
  for (const auto& [from, structure] : shooting_starts(problem, direct, failed)) {
    try {
      ShootingResult r = solve_shooting(problem, settings, structure);
      if (!r.converged || r.max_dynamic_pressure_excess > kLimitSlack ||
          (best && r.program.flight.apogee_m <= best->result.program.flight.apogee_m))
        continue;
      const double fine = fly_structure(problem, refined(settings), r.structure).flight.apogee_m;
      best = GeneralShootingOptimum{std::move(r), from, 0.0, spec.max_thrust_N(),
                                    problem.max_mass_flow};
      best->apogee_error_estimate_m = best->result.program.flight.apogee_m - fine;
    } catch (const PhysicsError&) {
    } catch (const std::invalid_argument&) {
    }
  }
  return best;
}

AscentDynamics flight_dynamics(const FlightModel& model) {
  const auto m = std::make_shared<const FlightModel>(model);
  const double h_lo = model.atmosphere->min_altitude_m();
  const double h_hi = model.atmosphere->max_altitude_m();
  AscentDynamics d;
  d.drag = [m, h_lo, h_hi](double h, double v) {
    const AirState air = m->atmosphere->at(std::clamp(h, h_lo, h_hi));
    return m->drag_constant(air, v) * v * std::abs(v);
  };
  d.gravity = [m](double h) { return m->gravity->at(h); };
  d.density = [m, h_lo, h_hi](double h) {
    return m->atmosphere->at(std::clamp(h, h_lo, h_hi)).density_kg_m3;
  };
  if (model.drag->is_constant()) {
    // D = K(h) v |v| with K = Cd rho(h) S / 2: the v-derivatives exact, the h-derivatives by
    // central differences on the air at h - dh, h, h + dh (three evaluations for D, c and
    // their partials; partials_by_differences needs thirteen).
    d.partials = [m, h_lo, h_hi](double h, double v, double dh, double dv) {
      (void)dv;
      auto air = [&](double z) { return m->atmosphere->at(std::clamp(z, h_lo, h_hi)); };
      const AirState a0 = air(h), ap = air(h + dh), am = air(h - dh);
      const double k0 = m->drag_constant(a0, v), kp = m->drag_constant(ap, v),
                   km = m->drag_constant(am, v);
      const double k_h = (kp - km) / (2.0 * dh);
      DynamicsPartials p;
      p.D = k0 * v * std::abs(v);
      p.D_v = 2.0 * k0 * std::abs(v);
      p.D_vv = 2.0 * k0 * (v < 0.0 ? -1.0 : 1.0);
      p.D_h = k_h * v * std::abs(v);
      p.D_hv = 2.0 * k_h * std::abs(v);
      p.g = m->gravity->at(h);
      p.g_h = (m->gravity->at(h + dh) - m->gravity->at(h - dh)) / (2.0 * dh);
      if (m->thrust->is_constant()) {
        p.c = m->thrust->exhaust_velocity(0.0);
      } else {
        const double c0 = m->thrust->exhaust_velocity(a0.pressure_Pa);
        const double cp = m->thrust->exhaust_velocity(ap.pressure_Pa);
        const double cm = m->thrust->exhaust_velocity(am.pressure_Pa);
        p.c = c0;
        p.c_h = (cp - cm) / (2.0 * dh);
        p.c_hh = (cp - 2.0 * c0 + cm) / (dh * dh);
      }
      return p;
    };
  }
  d.kink_mach = model.drag->kinks();
  if (d.kink_mach.size() > kMaxHeldKinks)
    d.kink_mach.clear();  // a fine table: the smooth curve it samples (general_optimum.hpp)
  if (!d.kink_mach.empty()) {
    d.speed_of_sound = [m, h_lo, h_hi](double h) {
      return m->atmosphere->at(std::clamp(h, h_lo, h_hi)).speed_of_sound_m_s;
    };
  }
  d.exhaust_velocity = [m, h_lo, h_hi](double h) {
    return m->thrust->is_constant() ? m->thrust->exhaust_velocity(0.0)
                                    : m->thrust->exhaust_velocity(
                                          m->atmosphere->at(std::clamp(h, h_lo, h_hi)).pressure_Pa);
  };
  return d;
}

DirectProblem general_direct_problem(const FlightModel& model, const CaseSpec& spec) {
  DirectProblem p;
  p.dynamics = flight_dynamics(model);
  p.m_o = model.m_o;
  p.m_r = model.m_r;
  p.h_o = 0.0;
  const double c_launch = model.launch_exhaust_velocity();  // > 0, or the reason it is not
  if (const auto t_max = spec.max_thrust_N()) {
    p.max_mass_flow = *t_max / c_launch;
  }
  const FlightLimits limits = flight_limits(spec);
  p.max_dynamic_pressure_Pa = limits.dynamic_pressure_Pa;
  p.max_acceleration_m_s2 = limits.acceleration_m_s2;
  return p;
}

DirectSettings general_direct_settings() {
  DirectSettings s;
  s.segments = kGeneralDirectSegments;
  s.min_burn_steps = 256;
  s.coast_steps = 200;
  s.xtol_rel = 1e-6;
  s.ftol_rel = 1e-10;
  s.max_evaluations = 4000;
  return s;
}

GeneralDirectOptimum optimize_general_direct(const FlightModel& model, const CaseSpec& spec,
                                             const std::vector<DirectSegment>& warm_start) {
  GeneralDirectOptimum o;
  // Measured on configs/us1976.json (r = 4, 6, 8): about 1-1.5 s a case, integration error
  // (apogee_error_estimate_m) below 2 m, i.e. a few 1e-6 of the apogee.
  o.settings = general_direct_settings();
  o.max_thrust = spec.max_thrust_N();
  const DirectProblem problem = general_direct_problem(model, spec);
  o.max_mass_flow = problem.max_mass_flow;
  o.result = solve_direct(problem, o.settings, warm_start);
  DirectSettings fine = o.settings;
  fine.steps_per_segment *= 2;
  fine.min_burn_steps *= 2;
  fine.coast_steps *= 2;
  o.apogee_error_estimate_m =
      o.result.flight.apogee_m - fly_program(problem, o.result.program, fine).apogee_m;
  return o;
}

}  // namespace apogee

// The motor strategy (engine.thrust_curve) for every model: the motor as it is, and its best
// time scale, flown by fly_motor on the case's flight model.

#include <algorithm>

#include <fmt/format.h>

#include "apogee/case/general_optimum.hpp"
#include "apogee/core/error.hpp"
#include "apogee/models/liftoff.hpp"
#include "paper_case.hpp"

namespace apogee {

namespace {

// The series of the motor's flight at time scale s: the curve's rows (samples of the flight, at
// the same times s t_i) are kinks of the thrust and the acceleration.
TimeSeries motor_series(const FlightModel& model, const Motor& motor, double s,
                        const std::vector<FlightSample>& samples) {
  TimeSeries series = series_of(model, samples);
  for (double t : motor.curve.times())
    series.kinks.time_s.push_back(s * t);
  return series;
}

// The motor at time scale s, with its loads.
FamilyFlight fly_scaled(const FlightModel& model, const Motor& motor, double s,
                        const AdaptiveSettings& settings) {
  std::vector<FlightSample> samples;
  const MotorFlight m = fly_motor(model, motor, s, settings, &samples);
  return {m.trajectory, loads_of(motor_series(model, motor, s, samples)), std::nullopt};
}

const Motor& motor_of(const CaseSpec& spec) {
  if (!spec.motor)
    throw PhysicsError(fmt::format("the {} strategy needs a motor (engine.thrust_curve)",
                                   info(Strategy::kThrustCurve).cli_name));
  return *spec.motor;
}

}  // namespace

FamilyFlight fly_motor_case(const CaseSpec& spec, double time_scale) {
  return fly_scaled(flight_model(spec), motor_of(spec), time_scale, adaptive_settings(spec));
}

MotorFlyer vertical_motor_flyer(const CaseSpec& spec) {
  return [model = flight_model(spec), &motor = motor_of(spec)](
             double s, const AdaptiveSettings& settings, FlightLoads* loads) {
    if (loads == nullptr)
      return fly_motor(model, motor, s, settings);
    std::vector<FlightSample> samples;
    MotorFlight m = fly_motor(model, motor, s, settings, &samples);
    *loads = loads_of(motor_series(model, motor, s, samples));
    return m;
  };
}

MotorResult optimize_motor(const CaseSpec& spec) {
  return optimize_motor(spec, vertical_motor_flyer(spec));
}

MotorResult optimize_motor(const CaseSpec& spec, const MotorFlyer& fly) {
  MotorResult r(motor_of(spec));
  const FlightModel model = flight_model(spec);
  const AdaptiveSettings settings = adaptive_settings(spec);
  const FlightLimits limits = flight_limits(spec);
  r.as_is = fly(1.0, settings, &r.as_is_loads);
  r.as_is_broken_limits = broken_limits(r.as_is_loads, limits);
  r.apogee_error_estimate_m =
      r.as_is.trajectory.apogee_m - fly(1.0, refined(settings), nullptr).trajectory.apogee_m;
  const double s_max = motor_max_time_scale(r.motor, model.m_o, model.gravity->at(0.0));
  r.search.lo = kMotorTimeScaleLower;
  r.search.hi = std::min(kMotorTimeScaleUpper, s_max);
  r.search.result = maximize_flight_apogee(
      [&](double s) { return fly(s, settings, nullptr).trajectory.apogee_m; }, r.search.lo,
      r.search.hi, std::clamp(1.0, r.search.lo, r.search.hi), spec.solver.search);
  // Within the limits: the loads fall as the burn slows (s grows).
  // A scale at which the rocket does not fly (it stays on the pad, or falls back) has no loads.
  auto fly_or_not = [&](double s) {
    FamilyFlight out;
    try {
      const MotorFlight m = fly(s, settings, &out.loads);
      out.trajectory = m.trajectory;
      return out;
    } catch (const LiftoffError&) {
    } catch (const FallBackError&) {
    }
    FamilyFlight none;
    none.loads.thrust_N.value = none.loads.acceleration_m_s2.value = 0.0;
    none.loads.dynamic_pressure_Pa.value = 0.0;
    return none;
  };
  const LimitedOptimum best = limited_optimum(fly_or_not, r.search.result.x, r.search.hi, false,
                                              limits, "time scale of the motor's");
  r.best_unconstrained_time_scale = r.search.result.x;
  r.best_active_limit = best.active;
  r.best_infeasible = best.infeasible;
  r.best_loads = best.flight.loads;
  r.best_broken_limits = broken_limits(r.best_loads, limits);
  r.best_time_scale = best.decision;
  r.best = fly(best.decision, settings, nullptr);
  return r;
}

Simulation simulate_motor(const CaseSpec& spec, std::optional<double> time_scale) {
  const Motor& motor = motor_of(spec);
  const FlightModel model = flight_model(spec);
  Simulation sim;
  sim.time_scale = time_scale.value_or(1.0);
  std::vector<FlightSample> samples;
  sim.summaries.emplace_back(
      "adaptive",
      fly_motor(model, motor, *sim.time_scale, adaptive_settings(spec), &samples).trajectory);
  sim.series = motor_series(model, motor, *sim.time_scale, samples);
  sim.models = model.description();
  return sim;
}

}  // namespace apogee

// The motor strategy (engine.thrust_curve) for every model: the motor as it is, and its best
// time scale, flown by fly_motor on the case's flight model.

#include <algorithm>

#include "apogee/case/general_optimum.hpp"
#include "apogee/core/error.hpp"
#include "paper_case.hpp"

namespace apogee {

MotorResult optimize_motor(const CaseSpec& spec) {
  if (!spec.motor)
    throw PhysicsError("the thrust_curve strategy needs a motor (engine.thrust_curve)");
  const FlightModel model = flight_model(spec);
  const AdaptiveSettings settings = adaptive_settings(spec);
  MotorResult r{*spec.motor, fly_motor(model, *spec.motor, 1.0, settings), 0, {}, {}};
  r.apogee_error_estimate_m = r.as_is.trajectory.apogee_m -
                              fly_motor(model, r.motor, 1.0, refined(settings)).trajectory.apogee_m;
  const double s_max = motor_max_time_scale(r.motor, model.m_o, model.gravity->at(0.0));
  r.search.lo = kMotorTimeScaleLower;
  r.search.hi = std::min(kMotorTimeScaleUpper, s_max);
  r.search.result = maximize_flight_apogee(
      [&](double s) { return fly_motor(model, r.motor, s, settings).trajectory.apogee_m; },
      r.search.lo, r.search.hi, std::clamp(1.0, r.search.lo, r.search.hi), spec.solver.search);
  r.best = fly_motor(model, r.motor, r.search.result.x, settings);
  return r;
}

Simulation simulate_motor(const CaseSpec& spec, std::optional<double> time_scale) {
  if (!spec.motor)
    throw PhysicsError("the thrust_curve strategy needs a motor (engine.thrust_curve)");
  const FlightModel model = flight_model(spec);
  Simulation sim;
  sim.time_scale = time_scale.value_or(1.0);
  std::vector<FlightSample> samples;
  sim.summaries.emplace_back(
      "adaptive",
      fly_motor(model, *spec.motor, *sim.time_scale, adaptive_settings(spec), &samples).trajectory);
  for (const FlightSample& s : samples)
    sim.series.push(s.phase, s.t_s, s.m_kg, s.mass_flow_kg_s, s.thrust_N, s.v_m_s, s.h_m);
  fill_derived_columns(model, sim.series);
  sim.models = model.description();
  return sim;
}

}  // namespace apogee

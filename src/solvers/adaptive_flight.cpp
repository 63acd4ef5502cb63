// Flights of a FlightModel by Boost.Odeint's adaptive Dormand-Prince 5(4)
// (adaptive_flight.hpp): the burn to burnout, the coast to apogee, events on the dense output.

#include "apogee/solvers/adaptive_flight.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/models/ascent_steppers.hpp"

namespace apogee {
namespace {

namespace odeint = boost::numeric::odeint;

// Thrust and mass flow of `program` (coast: none) at the state x with conditions c.
Propulsion propulsion(bool burning, BurnProgram program, double parameter, const AscentState& x,
                      const LocalConditions& c) {
  if (!burning) {
    return coasting();
  }
  return program == BurnProgram::kConstantFlow ? constant_mass_flow(parameter, c)
                                               : constant_q_throttle(parameter, x, c);
}

// The one equation of motion (equation_of_motion.hpp) of the flight model under the program.
auto flight_ode(const FlightModel& f, bool burning, BurnProgram program, double parameter) {
  return ascent_ode(f, [=](const AscentState& x, const LocalConditions& c) {
    return propulsion(burning, program, parameter, x, c);
  });
}

// Time in [t0, t1] where `component` of the dense-output interpolant crosses `level`.
template <class Stepper>
double locate(const Stepper& stepper, Eigen::Index component, double level) {
  AscentState x;
  auto f = [&](double t) {
    stepper.calc_state(t, x);
    return x[component] - level;
  };
  const double t0 = stepper.previous_time();
  const double t1 = stepper.current_time();
  const double f0 = f(t0), f1 = f(t1);
  if (f0 == 0.0)
    return t0;
  if (f1 == 0.0 || (f0 > 0.0) == (f1 > 0.0))
    return t1;
  return solve_bracketed(f, t0, t1, f0, f1).root();
}

// One flight: the model, the program, the settings and the samples being recorded.
struct Flight {
  const FlightModel& f;
  BurnProgram program;
  double parameter;
  const AdaptiveSettings& s;
  std::vector<FlightSample>* samples;

  void record(bool burn, double t, const AscentState& x) const {
    if (samples) {
      const LocalConditions c = local_conditions(f, x);
      const Propulsion p = propulsion(burn, program, parameter, x, c);
      samples->push_back({burn ? "burn" : "coast", t, x[kAltitude], x[kVelocity], x[kMass],
                          p.mass_flow_kg_s, p.thrust_N});
    }
  }
  // Burn from rest at h = 0 until m = m_r: the burnout state, its time in t_r.
  AscentState burn(double mass_flow_0, double& t_r) const;
};

AscentState Flight::burn(double mass_flow_0, double& t_r) const {
  const auto rhs = flight_ode(f, true, program, parameter);
  auto stepper = make_ascent_dense_output(s.atol, s.rtol);
  const AscentState x0(0.0, 0.0, f.m_o);
  const double burn_guess = (f.m_o - f.m_r) / mass_flow_0;
  stepper.initialize(x0, 0.0, 1e-4 * burn_guess);
  record(true, 0.0, x0);
  AscentState burnout;
  for (int steps = 1;; ++steps) {
    stepper.do_step(rhs);
    const AscentState& xc = stepper.current_state();
    check_flight_state(f, s, xc, stepper.current_time(), steps, "burn");
    if (xc[kMass] <= f.m_r) {
      t_r = locate(stepper, kMass, f.m_r);
      stepper.calc_state(t_r, burnout);
      burnout[kMass] = f.m_r;
      break;
    }
    if (xc[kVelocity] < 0.0) {
      if (program == BurnProgram::kConstantQ) {
        // T = m g + K q^2 with D = K v^2 never falls below the weight and the drag: only a
        // drag too small for the sum to exceed the weight's round-off lets the rocket sink.
        const double K = local_conditions(f, xc).drag_constant_kg_m;
        throw PhysicsError(fmt::format(
            "the rocket sinks during the burn at constant q at t = {} s: its thrust m g + K q^2 "
            "exceeds the weight by K q^2 = {:.3g} N (K = {:.3g} kg/m), too little drag for the "
            "throttle law to climb; without drag the best burn is an impulse",
            stepper.current_time(), K * parameter * parameter, K));
      }
      throw PhysicsError(fmt::format(
          "the rocket falls back during the burn at t = {} s (mass {} kg): thrust below weight",
          stepper.current_time(), xc[kMass]));
    }
    record(true, stepper.current_time(), xc);
  }
  record(true, t_r, burnout);
  return burnout;
}

}  // namespace

void check_flight_state(const FlightModel& f, const AdaptiveSettings& s, const AscentState& x,
                        double t, int steps, const char* phase) {
  if (!x.allFinite()) {
    throw PhysicsError(fmt::format("the {} became non-finite at t = {} s", phase, t));
  }
  const double h = x[kAltitude];
  if (h > f.atmosphere->max_altitude_m() || h < f.atmosphere->min_altitude_m()) {
    f.atmosphere->at(h);  // throws the model's own message
    throw PhysicsError(fmt::format("the {} left the atmosphere model at h = {} m", phase, h));
  }
  if (steps > s.max_steps) {
    throw PhysicsError(fmt::format("the {} needs more than {} steps of the adaptive integrator",
                                   phase, s.max_steps));
  }
}

Trajectory coast_adaptive(const FlightModel& f, const AdaptiveSettings& s,
                          const AscentState& burnout, double t_r,
                          std::vector<FlightSample>* samples) {
  const auto rhs =
      ascent_ode(f, [](const AscentState&, const LocalConditions&) { return coasting(); });
  auto record = [&](double t, const AscentState& x) {
    if (samples)
      samples->push_back({"coast", t, x[kAltitude], x[kVelocity], x[kMass], 0.0, 0.0});
  };
  const double g0 = f.gravity->at(burnout[kAltitude]);
  auto stepper = make_ascent_dense_output(s.atol, s.rtol, coast_max_step(burnout[kVelocity], g0));
  stepper.initialize(burnout, t_r, 1e-4 * std::max(burnout[kVelocity] / g0, 1e-3));
  AscentState apogee = burnout;
  double t_a = t_r;
  // A coast whose longest step the clock cannot resolve at t_r (a burn that barely climbs, v_r
  // of 1e-20 m/s): no step is possible, and the coast is the vacuum's, v_r^2 / (2 g) in v_r / g
  // (drag and the change of g over it below round-off).
  if (burnout[kVelocity] > 0.0 && !(t_r + coast_max_step(burnout[kVelocity], g0) > t_r)) {
    t_a = t_r + burnout[kVelocity] / g0;
    apogee[kAltitude] += 0.5 * burnout[kVelocity] * burnout[kVelocity] / g0;
    apogee[kVelocity] = 0.0;
  }
  for (int steps = 1; burnout[kVelocity] > 0.0 && apogee[kVelocity] > 0.0; ++steps) {
    stepper.do_step(rhs);
    const AscentState& xc = stepper.current_state();
    check_flight_state(f, s, xc, stepper.current_time(), steps, "coast");
    if (xc[kVelocity] <= 0.0) {
      t_a = locate(stepper, kVelocity, 0.0);
      stepper.calc_state(t_a, apogee);
      apogee[kVelocity] = 0.0;
      break;
    }
    record(stepper.current_time(), xc);
  }
  record(t_a, apogee);
  Trajectory traj;
  traj.burn_time_s = t_r;
  traj.burnout_velocity_m_s = burnout[kVelocity];
  traj.burnout_altitude_m = burnout[kAltitude];
  traj.coast_time_s = t_a - t_r;
  traj.apogee_m = apogee[kAltitude];
  traj.coast_altitude_m = apogee[kAltitude] - burnout[kAltitude];
  return traj;
}

namespace {

const char* program_name(BurnProgram program) {
  return program == BurnProgram::kConstantFlow ? "constant mass flow (kg/s)" : "constant q (m/s)";
}

}  // namespace

double program_mass_flow(const FlightModel& model, BurnProgram program, double parameter,
                         double h_m, double v_m_s, double m_kg) {
  const AscentState x(h_m, v_m_s, m_kg);
  return propulsion(true, program, parameter, x, local_conditions(model, x)).mass_flow_kg_s;
}

Trajectory fly_adaptive(const FlightModel& f, BurnProgram program, double parameter,
                        const AdaptiveSettings& s, std::vector<FlightSample>* samples) {
  if (!(parameter > 0.0 && std::isfinite(parameter))) {
    throw PhysicsError(
        fmt::format("the burn parameter must be > 0 and finite, got {}", value_text(parameter)));
  }
  const AscentState x0(0.0, 0.0, f.m_o);
  const LocalConditions c0 = local_conditions(f, x0);
  const Propulsion p0 = propulsion(true, program, parameter, x0, c0);
  check_liftoff(p0.thrust_N, f.m_o * c0.gravity_m_s2,
                fmt::format("{} {}", program_name(program), parameter));
  if (samples)
    samples->clear();
  const Flight flight{f, program, parameter, s, samples};
  double t_r = 0.0;
  const AscentState burnout = flight.burn(p0.mass_flow_kg_s, t_r);
  return coast_adaptive(f, s, burnout, t_r, samples);
}

}  // namespace apogee

// The flight on a solid motor's thrust curve (motor_flight.hpp): lift-off time, the largest time
// scale that lifts off, and the flight row interval by row interval.

#include "apogee/solvers/motor_flight.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/models/ascent_steppers.hpp"
#include "apogee/models/liftoff.hpp"

namespace apogee {
namespace {

namespace odeint = boost::numeric::odeint;

// The motor stretched by s: T_s(t) = T(t / s) / s and the mass on the pad.
struct ScaledMotor {
  const Motor& motor;
  double s;
  double m_o;

  double thrust(double t) const { return motor.curve.thrust(t / s) / s; }
  double mass(double t) const {
    return m_o - (motor.propellant_mass_kg - motor.propellant_left_kg(t, s));
  }
  double row_time(std::size_t i) const { return s * motor.curve.times()[i]; }
  std::size_t rows() const { return motor.curve.times().size(); }
};

// Thrust minus weight (and a force R held against it) on the pad at t.
double excess(const ScaledMotor& m, double g, double t, double resistance_N = 0.0) {
  return m.thrust(t) - m.mass(t) * g - resistance_N;
}

// Where the excess thrust is largest on the row interval [a, b]: at an end, or, where the thrust
// falls (the excess is concave there), at the stationary point T_s(t) = -T_s' c / g.
double best_on_interval(const ScaledMotor& m, double g, double a, double b) {
  const double slope = (m.thrust(b) - m.thrust(a)) / (b - a);
  double best = excess(m, g, a) > excess(m, g, b) ? a : b;
  if (slope < 0.0) {
    const double c = m.motor.exhaust_velocity_m_s();
    const double t_star = a + (-slope * c / g - m.thrust(a)) / slope;
    if (t_star > a && t_star < b && excess(m, g, t_star) > excess(m, g, best))
      best = t_star;
  }
  return best;
}

}  // namespace

double motor_liftoff_time(const Motor& motor, double time_scale, double m_o_kg, double g_m_s2,
                          double resistance_N) {
  const ScaledMotor m{motor, time_scale, m_o_kg};
  auto f = [&](double t) { return excess(m, g_m_s2, t, resistance_N); };
  if (f(0.0) > 0.0)
    return 0.0;
  for (std::size_t i = 1; i < m.rows(); ++i) {
    const double a = m.row_time(i - 1), b = m.row_time(i);
    const double best = best_on_interval(m, g_m_s2, a, b);
    if (f(best) > 0.0)
      return solve_bracketed(f, a, best, f(a), f(best)).root();
  }
  throw LiftoffError(fmt::format(
      "the motor's thrust (peak {:.6g} N at time scale {:.6g}) never exceeds the rocket's weight "
      "({:.6g} N at launch): it stays on the pad",
      motor.curve.peak_thrust_N() / time_scale, time_scale, m_o_kg * g_m_s2));
}

double motor_max_time_scale(const Motor& motor, double m_o_kg, double g_m_s2) {
  // T(tau) / (m(tau) g) at scale 1: linear over quadratic on each row interval, so its maximum
  // is found by sampling each interval finely (the search bound needs no more).
  const ScaledMotor m{motor, 1.0, m_o_kg};
  double best = 0.0;
  constexpr int kSamples = 64;
  for (std::size_t i = 1; i < m.rows(); ++i) {
    const double a = m.row_time(i - 1), b = m.row_time(i);
    for (int k = 0; k <= kSamples; ++k) {
      const double t = a + (b - a) * k / kSamples;
      best = std::max(best, m.thrust(t) / (m.mass(t) * g_m_s2));
    }
  }
  return best;
}

MotorFlight fly_motor(const FlightModel& f, const Motor& motor, double time_scale,
                      const AdaptiveSettings& s, std::vector<FlightSample>* samples) {
  if (!(time_scale > 0.0 && std::isfinite(time_scale))) {
    throw PhysicsError(
        fmt::format("the time scale must be > 0 and finite, got {}", value_text(time_scale)));
  }
  const ScaledMotor m{motor, time_scale, f.m_o};
  const double c = motor.exhaust_velocity_m_s();
  MotorFlight out;
  out.liftoff_time_s = motor_liftoff_time(motor, time_scale, f.m_o, f.gravity->at(0.0));
  if (samples)
    samples->clear();
  auto record = [&](const char* phase, double t, const AscentState& x) {
    if (samples) {
      const double thrust = t <= m.row_time(m.rows() - 1) ? m.thrust(t) : 0.0;
      samples->push_back({phase, t, x[kAltitude], x[kVelocity], x[kMass], thrust / c, thrust});
    }
  };
  // On the pad: the rows before lift-off, then lift-off.
  for (std::size_t i = 0; i < m.rows() && m.row_time(i) < out.liftoff_time_s; ++i)
    record("pad", m.row_time(i), AscentState(0.0, 0.0, m.mass(m.row_time(i))));
  AscentState x(0.0, 0.0, m.mass(out.liftoff_time_s));
  record("burn", out.liftoff_time_s, x);
  // The burn, one row interval at a time.
  const auto rhs = [&](const AscentState& y, AscentState& dydt, double t) {
    dydt = ascent_rate(y, local_conditions(f, y), constant_thrust(m.thrust(t), {c, 0, 0, 0}));
  };
  int steps = 0;
  double last_recorded = out.liftoff_time_s;
  auto observe = [&](const AscentState& y, double t) {
    check_flight_state(f, s, y, t, ++steps, "burn");
    if (y[kVelocity] < 0.0) {
      throw FallBackError(fmt::format(
          "the rocket falls back after lift-off at t = {} s: the thrust ({} N) is below the "
          "weight (apogee does not model the pad catching it)",
          t, m.thrust(t)));
    }
    if (t > last_recorded) {  // each segment starts where the last one ended
      record("burn", t, y);
      last_recorded = t;
    }
  };
  double t = out.liftoff_time_s;
  for (std::size_t i = 1; i < m.rows(); ++i) {
    const double t1 = m.row_time(i);
    if (t1 <= t)
      continue;
    auto stepper = make_ascent_controlled(s.atol, s.rtol);
    odeint::integrate_adaptive(stepper, rhs, x, t, t1, 1e-3 * (t1 - t), observe);
    x[kMass] = m.mass(t1);  // the closed form: exact at the row
    t = t1;
  }
  x[kMass] = f.m_r;
  out.trajectory = coast_adaptive(f, s, x, t, samples);
  return out;
}

}  // namespace apogee

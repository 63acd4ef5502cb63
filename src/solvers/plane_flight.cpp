// A flight in the launch plane: the pad, the rail, the burn, the coast and the fall
// (docs/theory/plane.md), each phase integrated to its event.

#include "apogee/solvers/plane_flight.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/models/ascent_steppers.hpp"
#include "apogee/models/liftoff.hpp"
#include "apogee/solvers/motor_flight.hpp"

namespace apogee {
namespace {

namespace odeint = boost::numeric::odeint;

constexpr double kNoEnd = std::numeric_limits<double>::infinity();
constexpr double kDegPerRad = 180.0 / M_PI;

enum class Phase { kRail, kBurn, kCoast, kDescent };

const char* phase_name(Phase phase) {
  switch (phase) {
    case Phase::kRail:
      return "rail";
    case Phase::kBurn:
      return "burn";
    case Phase::kCoast:
      return "coast";
    case Phase::kDescent:
      return "descent";
  }
  return "";
}

// One flight: the model, the burn, the settings, the samples and what is measured on the way.
class PlaneRun {
 public:
  PlaneRun(const PlaneModel& p, const PlaneBurn& burn, const AdaptiveSettings& s,
           std::vector<PlaneSample>* samples)
      : p_(p), burn_(burn), s_(s), samples_(samples) {}

  PlaneFlight fly();

 private:
  const PlaneModel& p_;
  const PlaneBurn& burn_;
  const AdaptiveSettings& s_;
  std::vector<PlaneSample>* samples_;
  PlaneFlight out_;
  int steps_ = 0;
  bool burning_ = true;
  double dt_ = 1e-3;

  double motor_time(std::size_t row) const {
    return burn_.parameter * burn_.motor->curve.times()[row];
  }
  double motor_end() const { return motor_time(burn_.motor->curve.times().size() - 1); }
  Propulsion propulsion(double t, const PlaneState& x, const PlaneAir& a) const;
  PlaneState rate(Phase phase, double t, const PlaneState& x) const;
  void record(Phase phase, double t, const PlaneState& x);
  void check(Phase phase, double t, const PlaneState& x);
  template <class Event>
  bool advance(Phase phase, PlaneState& x, double& t, double t_end, Event event, double max_dt);
  template <class Event>
  bool burn_until(Phase phase, PlaneState& x, double& t, Event event);
  PlaneState liftoff(double& t);
  double burn_left(const PlaneState& x) const;
  void burn_out(PlaneState& x, double t);
  bool rail(PlaneState& x, double& t);
  void burn(PlaneState& x, double& t);
  void coast_and_fall(PlaneState& x, double& t);
};

Propulsion PlaneRun::propulsion(double t, const PlaneState& x, const PlaneAir& a) const {
  if (!burning_)
    return coasting();
  switch (burn_.law) {
    case PlaneBurn::Law::kMotor: {
      const double thrust = burn_.motor->curve.thrust(t / burn_.parameter) / burn_.parameter;
      return {thrust, thrust / burn_.motor->exhaust_velocity_m_s()};
    }
    case PlaneBurn::Law::kConstantFlow:
      return {burn_.parameter * a.exhaust_velocity_m_s, burn_.parameter};
    case PlaneBurn::Law::kConstantQ: {
      const double thrust =
          x[kPlaneMass] * a.gravity_m_s2 + a.drag_constant_kg_m * burn_.parameter * burn_.parameter;
      return {thrust, thrust / a.exhaust_velocity_m_s};
    }
  }
  return coasting();
}

PlaneState PlaneRun::rate(Phase phase, double t, const PlaneState& x) const {
  const PlaneAir a = plane_air(p_, x);
  const Propulsion thrust = propulsion(t, x, a);
  switch (phase) {
    case Phase::kRail:
      return rail_rate(p_, x, a, thrust);
    case Phase::kDescent:
      return fall_rate(p_, x, a);
    case Phase::kBurn:
    case Phase::kCoast:
      break;
  }
  return plane_rate(p_, x, a, thrust);
}

void PlaneRun::record(Phase phase, double t, const PlaneState& x) {
  const PlaneAir a = plane_air(p_, x);
  if ((phase == Phase::kBurn || phase == Phase::kCoast) &&
      std::abs(a.alpha_rad) * kDegPerRad > out_.max_angle_of_attack_deg) {
    out_.max_angle_of_attack_deg = std::abs(a.alpha_rad) * kDegPerRad;
    out_.max_angle_of_attack_time_s = t;
  }
  if (samples_)
    samples_->push_back({phase_name(phase), t, x, propulsion(t, x, a), a});
}

void PlaneRun::check(Phase phase, double t, const PlaneState& x) {
  if (!x.allFinite())
    throw PhysicsError(fmt::format("the {} became non-finite at t = {} s", phase_name(phase), t));
  const Atmosphere& air = *p_.flight.atmosphere;
  if (x[kHeight] > air.max_altitude_m() || x[kHeight] < air.min_altitude_m()) {
    air.at(x[kHeight]);  // throws the model's own message
    throw PhysicsError(
        fmt::format("the {} left the atmosphere model at z = {} m", phase_name(phase), x[kHeight]));
  }
  if (++steps_ > s_.max_steps) {
    throw PhysicsError(fmt::format("the flight needs more than {} steps of the adaptive integrator",
                                   s_.max_steps));
  }
}

// Integrates `phase` from (x, t) to t_end, or until event(x) <= 0, which it locates on the
// Dormand-Prince step from the last accepted state; true when the event ended it.
template <class Event>
bool PlaneRun::advance(Phase phase, PlaneState& x, double& t, double t_end, Event event,
                       double max_dt) {
  const auto rhs = [&](const PlaneState& y, PlaneState& dydt, double tt) {
    dydt = rate(phase, tt, y);
  };
  auto stepper = make_plane_controlled(s_.atol, s_.rtol);
  PlaneDopri5 single;
  while (t < t_end) {
    const double h = std::min({dt_, t_end - t, max_dt});
    PlaneState x1 = x;
    double t1 = t, dt = h;
    if (stepper.try_step(rhs, x1, t1, dt) == odeint::fail) {
      dt_ = dt;
      continue;
    }
    dt_ = dt;
    if (h == t_end - t)
      t1 = t_end;  // the row or the end of the curve, exactly
    check(phase, t1, x1);
    if (event(x1) <= 0.0) {
      // The step from x, its first stage given (the FSAL stepper would reuse its last one).
      const PlaneState dxdt = rate(phase, t, x);
      PlaneState y, dydt;
      auto at = [&](double tau) {
        single.do_step(rhs, x, dxdt, t, y, dydt, tau);
        return event(y);
      };
      const double tau = solve_bracketed(at, 0.0, t1 - t, event(x), event(x1)).root();
      single.do_step(rhs, x, dxdt, t, y, dydt, tau);
      x = y;
      t += tau;
      record(phase, t, x);
      return true;
    }
    x = x1;
    t = t1;
    record(phase, t, x);
  }
  return false;
}

// The phase through the segments of the burn (the curve's rows), until the event or the burn's end.
template <class Event>
bool PlaneRun::burn_until(Phase phase, PlaneState& x, double& t, Event event) {
  if (burn_.law != PlaneBurn::Law::kMotor)
    return advance(phase, x, t, kNoEnd, event, kNoEnd);
  const std::size_t rows = burn_.motor->curve.times().size();
  for (std::size_t i = 1; i < rows; ++i) {
    if (motor_time(i) > t && advance(phase, x, t, motor_time(i), event, kNoEnd))
      return true;
  }
  return false;
}

// Held on the pad (the rail) until the force along it turns positive: the state at lift-off.
PlaneState PlaneRun::liftoff(double& t) {
  const FlightModel& f = p_.flight;
  PlaneState x = PlaneState::Zero();
  x[kPitch] = p_.rail.elevation_rad();
  x[kPlaneMass] = f.m_o;
  const PlaneAir a = plane_air(p_, x);
  const double sin_e = p_.rail.direction()[1];
  const double weight_along = f.m_o * a.gravity_m_s2 * sin_e;
  if (burn_.law == PlaneBurn::Law::kMotor) {
    const Motor& m = *burn_.motor;
    t = motor_liftoff_time(m, burn_.parameter, f.m_o, a.gravity_m_s2 * sin_e, a.drag_N);
    auto mass_at = [&](double when) {
      return f.m_o - (m.propellant_mass_kg - m.propellant_left_kg(when, burn_.parameter));
    };
    for (std::size_t i = 0; i < m.curve.times().size() && motor_time(i) < t; ++i) {
      PlaneState pad = x;
      pad[kPlaneMass] = mass_at(motor_time(i));
      if (samples_)
        samples_->push_back({"pad", motor_time(i), pad, propulsion(motor_time(i), pad, a), a});
    }
    x[kPlaneMass] = mass_at(t);
    return x;
  }
  t = 0.0;
  check_liftoff(propulsion(0.0, x, a).thrust_N - a.drag_N, weight_along,
                fmt::format("{} {}",
                            burn_.law == PlaneBurn::Law::kConstantFlow ? "constant mass flow (kg/s)"
                                                                       : "constant q (m/s)",
                            burn_.parameter));
  return x;
}

// Burnout at (x, t): the burn's summary, and the coast from here on.
void PlaneRun::burn_out(PlaneState& x, double t) {
  x[kPlaneMass] = p_.flight.m_r;
  burning_ = false;
  Trajectory& traj = out_.trajectory;
  traj.burn_time_s = t;
  traj.burnout_velocity_m_s = std::hypot(x[kVx], x[kVz]);
  traj.burnout_altitude_m = x[kHeight];
  out_.flight_path_angle_at_burnout_deg = std::atan2(x[kVz], x[kVx]) * kDegPerRad;
}

// What is left of the burn at x: the propellant above m_r (kg) for the laws that burn to it, 1
// for the motor (its curve's end is a segment's end, not an event).
double PlaneRun::burn_left(const PlaneState& x) const {
  return burn_.law == PlaneBurn::Law::kMotor ? 1.0 : x[kPlaneMass] - p_.flight.m_r;
}

// Along the rail from lift-off to its end: true when the burn ended on the rail (the rocket then
// coasts along it). @throw FallBackError when it stops on the rail.
bool PlaneRun::rail(PlaneState& x, double& t) {
  const double L = p_.rail.length_m;
  const Eigen::Vector2d e = p_.rail.direction();
  auto left = [&](const PlaneState& y) { return L - (y[kDownrange] * e[0] + y[kHeight] * e[1]); };
  auto end_or_burnout = [&](const PlaneState& y) { return std::min(left(y), burn_left(y)); };
  if (burn_until(Phase::kRail, x, t, end_or_burnout) && left(x) < burn_left(x))
    return false;
  burn_out(x, t);
  auto end_or_rest = [&](const PlaneState& y) {
    return std::min(left(y), y[kVx] * e[0] + y[kVz] * e[1]);
  };
  advance(Phase::kRail, x, t, kNoEnd, end_or_rest, kNoEnd);
  if (left(x) > 1e-9 * L) {
    throw FallBackError(fmt::format(
        "the burn ends on the rail and the rocket stops on it ({} m of its {} m left at t = {} s)",
        left(x), L, t));
  }
  return true;
}

// The free burn from the rail's end to burnout. @throw FallBackError when the apogee comes first.
void PlaneRun::burn(PlaneState& x, double& t) {
  auto apogee_or_burnout = [&](const PlaneState& y) { return std::min(y[kVz], burn_left(y)); };
  if (burn_until(Phase::kBurn, x, t, apogee_or_burnout) && x[kVz] < burn_left(x)) {
    throw FallBackError(fmt::format(
        "the apogee comes before burnout (at t = {} s, z = {} m): the thrust cannot hold the climb",
        t, x[kHeight]));
  }
  burn_out(x, t);
}

// The coast to the apogee and the ballistic fall to the ground.
void PlaneRun::coast_and_fall(PlaneState& x, double& t) {
  Trajectory& traj = out_.trajectory;
  const double g = p_.flight.gravity->at(x[kHeight]);
  dt_ = std::max(dt_, 1e-6);
  if (x[kVz] > 0.0) {
    advance(
        Phase::kCoast, x, t, kNoEnd, [](const PlaneState& y) { return y[kVz]; },
        coast_max_step(x[kVz], g));
  }
  traj.apogee_m = x[kHeight];
  traj.coast_time_s = t - traj.burn_time_s;
  traj.coast_altitude_m = traj.apogee_m - traj.burnout_altitude_m;
  out_.downrange_at_apogee_m = x[kDownrange];
  advance(
      Phase::kDescent, x, t, kNoEnd, [](const PlaneState& y) { return y[kHeight]; },
      0.1 * std::sqrt(2.0 * std::max(x[kHeight], 1e-3) / g));
  out_.impact_range_m = x[kDownrange];
  out_.impact_time_s = t;
}

PlaneFlight PlaneRun::fly() {
  if (samples_)
    samples_->clear();
  double t = 0.0;
  PlaneState x = liftoff(t);
  out_.liftoff_time_s = t;
  record(Phase::kRail, t, x);
  const bool burnt_on_rail = p_.rail.length_m > 0.0 && rail(x, t);
  out_.rail_exit_time_s = t;
  out_.rail_exit_velocity_m_s = std::hypot(x[kVx], x[kVz]);
  x[kPitch] = p_.rail.elevation_rad();
  x[kPitchRate] = 0.0;
  if (!burnt_on_rail)
    burn(x, t);
  coast_and_fall(x, t);
  return out_;
}

}  // namespace

PlaneFlight fly_plane(const PlaneModel& p, const PlaneBurn& burn, const AdaptiveSettings& s,
                      std::vector<PlaneSample>* samples) {
  if (!p.stability && p.rail.length_m == 0.0 && p.rail.elevation_deg != 90.0) {
    throw PhysicsError(
        "a point mass (no stability keys) leaves an inclined launcher only along a rail: at rest "
        "off the pad its velocity, along which it thrusts, turns across the launcher at once; "
        "give launch.rail_length_m > 0 or the stability keys (docs/theory/plane.md)");
  }
  if (!(burn.parameter > 0.0 && std::isfinite(burn.parameter))) {
    throw PhysicsError(
        fmt::format("the burn parameter must be > 0 and finite, got {}", burn.parameter));
  }
  return PlaneRun(p, burn, s, samples).fly();
}

}  // namespace apogee

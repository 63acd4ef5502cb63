// The flight of a given mass-flow schedule (schedule_flight.hpp): the schedule's checks, its
// rows fitted to the propellant the rocket has, and the flight open loop.

#include "apogee/solvers/schedule_flight.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/models/ascent_steppers.hpp"
#include "apogee/models/liftoff.hpp"

namespace apogee {

namespace odeint = boost::numeric::odeint;

namespace {

void check_schedule(const MassFlowSchedule& p) {
  const std::size_t n = p.t_s.size();
  if (n < 2 || p.mass_flow_kg_s.size() != n || !(p.impulse_kg >= 0.0)) {
    throw PhysicsError("a mass-flow schedule needs at least 2 rows of (time, flow >= 0)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p.t_s[i]) || !(p.mass_flow_kg_s[i] >= 0.0) ||
        !std::isfinite(p.mass_flow_kg_s[i]) || (i > 0 && p.t_s[i] < p.t_s[i - 1])) {
      throw PhysicsError(fmt::format(
          "mass-flow schedule row {}: times must not decrease and flows must be finite and >= 0",
          i));
    }
  }
}

// The rows that burn exactly `propellant` kg: cut where it runs out (the mass is quadratic in t
// on a row interval), or extended at the last flow.
MassFlowSchedule rows_for(const MassFlowSchedule& p, double propellant) {
  MassFlowSchedule out;
  double burnt = 0.0;
  out.t_s.push_back(p.t_s.front());
  out.mass_flow_kg_s.push_back(p.mass_flow_kg_s.front());
  for (std::size_t i = 1; i < p.t_s.size(); ++i) {
    const double dt = p.t_s[i] - p.t_s[i - 1], u0 = p.mass_flow_kg_s[i - 1];
    const double du = p.mass_flow_kg_s[i] - u0;
    const double step = 0.5 * (u0 + p.mass_flow_kg_s[i]) * dt;
    if (burnt + step >= propellant) {  // u0 tau + du tau^2 / (2 dt) = left
      const double left = propellant - burnt;
      const double a = 0.5 * du / dt, b = u0;
      const double tau = std::abs(a) * dt < 1e-12 * (b + 1e-300)
                             ? left / b
                             : (-b + std::sqrt(std::max(0.0, b * b + 4.0 * a * left))) / (2.0 * a);
      out.t_s.push_back(p.t_s[i - 1] + std::clamp(tau, 0.0, dt));
      out.mass_flow_kg_s.push_back(u0 + du * std::clamp(tau, 0.0, dt) / dt);
      return out;
    }
    burnt += step;
    out.t_s.push_back(p.t_s[i]);
    out.mass_flow_kg_s.push_back(p.mass_flow_kg_s[i]);
  }
  const double u_last = p.mass_flow_kg_s.back();
  if (!(u_last > 0.0)) {
    throw PhysicsError(
        fmt::format("the mass-flow schedule ends at flow 0 with {:.6g} kg of propellant left",
                    propellant - burnt));
  }
  out.t_s.push_back(p.t_s.back() + (propellant - burnt) / u_last);
  out.mass_flow_kg_s.push_back(u_last);
  return out;
}

}  // namespace

Trajectory fly_schedule(const FlightModel& f, const MassFlowSchedule& schedule,
                        const AdaptiveSettings& s, std::vector<FlightSample>* samples) {
  check_schedule(schedule);
  if (samples)
    samples->clear();
  const double impulse = std::min(schedule.impulse_kg, f.m_o - f.m_r);
  const double m_1 = f.m_o - impulse;
  AscentState x(0.0, f.exhaust_velocity(0.0) * std::log(f.m_o / m_1), m_1);
  const MassFlowSchedule p = rows_for(schedule, m_1 - f.m_r);
  double t = p.t_s.front();
  auto flow_at = [&](std::size_t i, double tt) {
    const double dt = p.t_s[i] - p.t_s[i - 1];
    const double w = dt > 0.0 ? (tt - p.t_s[i - 1]) / dt : 1.0;
    return p.mass_flow_kg_s[i - 1] + w * (p.mass_flow_kg_s[i] - p.mass_flow_kg_s[i - 1]);
  };
  auto record = [&](double tt, const AscentState& y, double u) {
    if (samples) {
      samples->push_back({"burn", tt, y[kAltitude], y[kVelocity], y[kMass], u,
                          u * f.exhaust_velocity(y[kAltitude])});
    }
  };
  record(t, x, p.mass_flow_kg_s.front());
  int steps = 0;
  double m_row = m_1;
  for (std::size_t i = 1; i < p.t_s.size(); ++i) {
    const double t1 = p.t_s[i];
    if (!(t1 > t))
      continue;
    const auto rhs = [&](const AscentState& y, AscentState& dydt, double tt) {
      const LocalConditions c = local_conditions(f, y);
      dydt = ascent_rate(y, c, constant_mass_flow(flow_at(i, tt), c));
    };
    auto observe = [&](const AscentState& y, double tt) {
      check_flight_state(f, s, y, tt, ++steps, "burn");
      if (y[kVelocity] < 0.0) {
        throw FallBackError(fmt::format(
            "the rocket falls back at t = {} s on the mass-flow schedule (flow {} kg/s)", tt,
            flow_at(i, tt)));
      }
      if (tt > t)
        record(tt, y, flow_at(i, tt));
    };
    auto stepper = make_ascent_controlled(s.atol, s.rtol);
    odeint::integrate_adaptive(stepper, rhs, x, t, t1, 1e-3 * (t1 - t), observe);
    m_row -= 0.5 * (p.mass_flow_kg_s[i - 1] + p.mass_flow_kg_s[i]) * (t1 - t);
    x[kMass] = m_row;  // the closed form: exact at the row
    t = t1;
  }
  x[kMass] = f.m_r;
  return coast_adaptive(f, s, x, t, samples);
}

}  // namespace apogee

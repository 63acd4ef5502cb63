// The general flight model (flight_model.hpp): drag constant and exhaust velocity at the local
// conditions, its state at launch as the paper's model, and its description.

#include "apogee/models/flight_model.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"

namespace apogee {

double FlightModel::drag_constant(const AirState& air, double v_m_s) const {
  const double cd =
      drag->is_constant() ? drag->at(0.0) : drag->at(std::abs(v_m_s) / air.speed_of_sound_m_s);
  return 0.5 * cd * air.density_kg_m3 * area_m2;  // Eq. 1b
}

double FlightModel::exhaust_velocity(double h_m) const {
  return thrust->is_constant() ? thrust->exhaust_velocity(0.0)
                               : thrust->exhaust_velocity(atmosphere->at(h_m).pressure_Pa);
}

LocalConditions local_conditions(const FlightModel& f, const AscentState& x) {
  const double h =
      std::clamp(x[kAltitude], f.atmosphere->min_altitude_m(), f.atmosphere->max_altitude_m());
  const AirState air = f.atmosphere->at(h);
  const double v = x[kVelocity];
  const double K = f.drag_constant(air, v);
  const double c = f.thrust->is_constant() ? f.thrust->exhaust_velocity(0.0)
                                           : f.thrust->exhaust_velocity(air.pressure_Pa);
  return {c, K, K * v * std::abs(v), f.gravity->at(x[kAltitude])};
}

double FlightModel::launch_exhaust_velocity() const {
  const double c = exhaust_velocity(0.0);
  if (c > 0.0 && std::isfinite(c))
    return c;
  // A nozzle's c(p_a) = v_e + (p_e - p_a) / (rho_e v_e) is lowest at the launch pressure.
  const double p_a = atmosphere->at(0.0).pressure_Pa;
  if (!std::isfinite(p_a)) {
    throw PhysicsError(fmt::format(
        "the thrust needs the air's pressure at launch, and the launch air has none (it is given "
        "by its density): give the atmosphere's temperature ({})",
        thrust->description()));
  }
  throw PhysicsError(fmt::format(
      "the thrust per unit mass flow at the launch pressure {} Pa is {}, not > 0: {}; a design "
      "exit pressure this far below the launch pressure makes the exit so large that the air "
      "pushes on it harder than the jet (flow separation is not modelled): raise "
      "engine.exit_pressure_atm",
      p_a, quantity_text(c, "m/s"), thrust->description()));
}

PaperModel FlightModel::at_launch() const {
  const AirState air = atmosphere->at(0.0);
  return {m_o, m_r, launch_exhaust_velocity(), drag_constant(air, 0.0), gravity->at(0.0)};
}

std::vector<std::string> FlightModel::description() const {
  return {atmosphere->description(), gravity->description(), thrust->description(),
          drag->description()};
}

}  // namespace apogee

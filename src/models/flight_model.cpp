#include "apogee/models/flight_model.hpp"

#include <algorithm>
#include <cmath>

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

PaperModel FlightModel::at_launch() const {
  const AirState air = atmosphere->at(0.0);
  return {m_o, m_r, exhaust_velocity(0.0), drag_constant(air, 0.0), gravity->at(0.0)};
}

std::vector<std::string> FlightModel::description() const {
  return {atmosphere->description(), gravity->description(), thrust->description(),
          drag->description()};
}

}  // namespace apogee

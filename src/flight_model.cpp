#include "apogee/flight_model.hpp"

#include <algorithm>
#include <cmath>

#include "apogee/us1976.hpp"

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
  const double h = std::clamp(x[kAltitude], f.atmosphere->min_altitude_m(),
                              f.atmosphere->max_altitude_m());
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

FlightModel flight_model(const CaseSpec& s) {
  const ModelSpec& m = s.models;
  FlightModel f;
  f.m_o = s.launch_mass_kg;
  f.m_r = s.dry_mass_kg;
  f.area_m2 = cross_section_area(s.diameter_m);
  AirState launch{};
  launch.density_kg_m3 = s.air_density_kg_m3;
  launch.pressure_Pa = s.air_pressure_Pa.value_or(std::nan(""));
  launch.temperature_K = s.air_temperature_K.value_or(std::nan(""));
  // Speed of sound sqrt(gamma p / rho) = sqrt(gamma R T) of the ideal gas.
  launch.speed_of_sound_m_s = std::sqrt(kAirGamma * launch.pressure_Pa / launch.density_kg_m3);
  switch (m.atmosphere) {
    case AtmosphereModel::kConstant:
      f.atmosphere = std::make_shared<ConstantAtmosphere>(launch);
      break;
    case AtmosphereModel::kExponential:
      f.atmosphere = std::make_shared<ExponentialAtmosphere>(launch, m.scale_height_m);
      break;
    case AtmosphereModel::kUs1976:
      f.atmosphere = std::make_shared<UsStandardAtmosphere1976>(m.launch_altitude_m);
      break;
  }
  const double z_launch = m.atmosphere == AtmosphereModel::kUs1976 ? m.launch_altitude_m : 0.0;
  if (m.gravity == GravityModel::kInverseSquare) {
    f.gravity =
        std::make_shared<InverseSquareGravity>(m.surface_gravity_m_s2, m.planet_radius_m, z_launch);
  } else {
    f.gravity = std::make_shared<ConstantGravity>(s.gravity_m_s2);
  }
  if (m.exit_pressure_Pa) {
    f.thrust = std::make_shared<DesignExitNozzle>(*s.chamber, *m.exit_pressure_Pa);
  } else {
    f.thrust = std::make_shared<ConstantJet>(s.jet_velocity_m_s);
  }
  if (m.cd_mach.empty()) {
    f.drag = std::make_shared<ConstantDragCoefficient>(s.drag_coefficient);
  } else {
    f.drag = std::make_shared<MachTableDragCoefficient>(m.cd_mach, m.cd_table);
  }
  return f;
}

}  // namespace apogee

// One validated case (case_spec.hpp): its drag constant, whether it is the paper's model, and
// the flight model it stands for.

#include "apogee/case/case_spec.hpp"

#include <cmath>
#include <memory>

#include "apogee/models/drag.hpp"
#include "apogee/models/us1976.hpp"

namespace apogee {

double CaseSpec::drag_constant_kg_m() const {
  return drag_constant(drag_coefficient, air_density_kg_m3, diameter_m);
}

bool CaseSpec::is_paper_model() const {
  return models.atmosphere == AtmosphereModel::kConstant &&
         models.gravity == GravityModel::kConstant && !models.exit_pressure_Pa &&
         models.cd_mach.empty();
}

PaperModel CaseSpec::paper_model() const {
  return {launch_mass_kg, dry_mass_kg, jet_velocity_m_s, drag_constant_kg_m(), gravity_m_s2};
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
    f.thrust = s.motor ? std::shared_ptr<const Thrust>(std::make_shared<MotorExhaust>(*s.motor))
                       : std::make_shared<ConstantJet>(s.jet_velocity_m_s);
  }
  if (m.cd_mach.empty()) {
    f.drag = std::make_shared<ConstantDragCoefficient>(s.drag_coefficient);
  } else {
    f.drag = std::make_shared<MachTableDragCoefficient>(m.cd_mach, m.cd_table);
  }
  return f;
}

PlaneModel plane_model(const CaseSpec& spec) {
  PlaneModel p;
  p.flight = flight_model(spec);
  p.diameter_m = spec.diameter_m;
  p.rail = {spec.launch.elevation_deg, spec.launch.rail_length_m};
  p.wind = spec.launch.wind;
  p.stability = spec.launch.stability;
  return p;
}

}  // namespace apogee

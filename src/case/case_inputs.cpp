// A case derived from its inputs (case_inputs.hpp): masses, air at launch, jet velocity, g.

#include "apogee/case/case_inputs.hpp"

#include <cmath>

#include "apogee/core/units.hpp"
#include "apogee/models/atmosphere.hpp"
#include "apogee/models/drag.hpp"
#include "apogee/models/gravity.hpp"
#include "apogee/models/thrust.hpp"
#include "apogee/models/us1976.hpp"

namespace apogee {
namespace {

std::optional<double> in_pascal(std::optional<double> atm, std::optional<double> pa) {
  if (atm)
    return *atm * units::kPascalPerAtmosphere;
  return pa;
}

void derive_vehicle(const CaseInputs& in, CaseSpec& s) {
  s.dry_mass_kg = in.dry_mass_kg.value();
  if (const auto& curve = s.models.thrust_curve) {
    // The rocket without its motor, plus the motor: loaded at launch, empty at burnout.
    s.motor = Motor{s.models.motor_name, *curve, in.motor_propellant_mass_kg.value(),
                    in.motor_mass_kg.value(), s.models.motor_file};
    s.launch_mass_kg = s.dry_mass_kg + s.motor->total_mass_kg;
    s.dry_mass_kg += s.motor->empty_mass_kg();
  } else if (in.mass_ratio) {
    s.launch_mass_kg = s.dry_mass_kg * *in.mass_ratio;  // Eq. 29a
  } else {
    s.launch_mass_kg = s.dry_mass_kg + in.propellant_mass_kg.value();  // Eq. 29b
  }
  s.diameter_m = in.diameter_m.value();
  s.max_acceleration_g = in.max_acceleration_g;
  s.max_dynamic_pressure_Pa = in.max_dynamic_pressure_Pa;
  if (s.models.cd_mach.empty()) {
    s.drag_coefficient = in.drag_coefficient.value();
  } else {
    s.drag_coefficient = MachTableDragCoefficient(s.models.cd_mach, s.models.cd_table).at(0.0);
  }
}

// The model parameters present replace ModelSpec's defaults.
void derive_model_parameters(const CaseInputs& in, ModelSpec& m) {
  const std::pair<const std::optional<double>&, double*> parameters[] = {
      {in.scale_height_m, &m.scale_height_m},
      {in.launch_altitude_m, &m.launch_altitude_m},
      {in.surface_gravity_m_s2, &m.surface_gravity_m_s2},
      {in.planet_radius_m, &m.planet_radius_m},
      {in.rtol, &m.rtol},
      {in.atol_m, &m.atol},
  };
  for (const auto& [value, member] : parameters) {
    if (value)
      *member = *value;
  }
  if (auto pe = in_pascal(in.exit_pressure_atm, in.exit_pressure_Pa))
    m.exit_pressure_Pa = *pe;
}

// The air at launch: the standard's at the launch site (from the model flown), or as given.
void derive_air(const CaseInputs& in, CaseSpec& s) {
  if (s.models.atmosphere == AtmosphereModel::kUs1976) {
    const AirState air = standard_air_at_launch(s.models.launch_altitude_m);
    s.air_pressure_Pa = air.pressure_Pa;
    s.air_temperature_K = air.temperature_K;
    s.air_density_kg_m3 = air.density_kg_m3;
    return;
  }
  s.air_pressure_Pa = in_pascal(in.air_pressure_atm, in.air_pressure_Pa);
  if (in.air_density_kg_m3) {
    s.air_density_kg_m3 = *in.air_density_kg_m3;
  } else {
    s.air_temperature_K = in.air_temperature_K.value();
    s.air_density_kg_m3 = ideal_gas_density(s.air_pressure_Pa.value(), *s.air_temperature_K,
                                            in.air_gas_constant_J_kgK.value());
  }
}

// The jet velocity at launch: given, the ideal expansion to the ambient pressure, or the
// effective exhaust velocity of the design-exit nozzle flown.
void derive_engine(const CaseInputs& in, CaseSpec& s) {
  s.max_thrust_to_weight = in.max_thrust_to_weight;
  if (in.jet_velocity_m_s) {
    s.jet_velocity_m_s = *in.jet_velocity_m_s;
    return;
  }
  if (in.isp_s) {
    s.jet_velocity_m_s = *in.isp_s * units::kStandardGravity;  // c = Isp g0
    return;
  }
  if (s.motor) {
    s.jet_velocity_m_s = s.motor->exhaust_velocity_m_s();  // c = I / m_p
    return;
  }
  ChamberState ch{};
  ch.temperature_K = in.chamber_temperature_K.value();
  ch.pressure_Pa = in_pascal(in.chamber_pressure_atm, in.chamber_pressure_Pa).value();
  ch.gamma = in.gamma.value();
  ch.gas_constant_J_kgK = in.molar_mass_kg_kmol ? units::kMolarGasConstant / *in.molar_mass_kg_kmol
                                                : in.jet_gas_constant_J_kgK.value();
  s.chamber = ch;
  if (ch.pressure_Pa > s.air_pressure_Pa.value()) {
    s.jet_velocity_m_s = ideal_jet_velocity(ch, s.air_pressure_Pa.value());
  }
  const auto& p_e = s.models.exit_pressure_Pa;
  if (p_e && *p_e < ch.pressure_Pa) {
    s.jet_velocity_m_s = DesignExitNozzle(ch, *p_e).exhaust_velocity(s.air_pressure_Pa.value());
  }
}

// g at launch: given, or the gravity model's at the launch site (from the model flown).
void derive_gravity(const CaseInputs& in, CaseSpec& s) {
  const ModelSpec& m = s.models;
  if (in.gravity_m_s2) {
    s.gravity_m_s2 = *in.gravity_m_s2;
  } else if (m.gravity == GravityModel::kInverseSquare) {
    const double z_L = m.atmosphere == AtmosphereModel::kUs1976 ? m.launch_altitude_m : 0.0;
    // A planet no larger than the launch site's depth: the model refuses it when flown.
    s.gravity_m_s2 =
        m.planet_radius_m + z_L > 0.0
            ? InverseSquareGravity(m.surface_gravity_m_s2, m.planet_radius_m, z_L).at(0.0)
            : std::nan("");
  } else {
    s.gravity_m_s2 = m.surface_gravity_m_s2;
  }
}

// The launch, the wind and the rocket's stability (docs/theory/plane.md).
void derive_launch(const CaseInputs& in, CaseSpec& s) {
  LaunchSpec& l = s.launch;
  l.elevation_deg = in.elevation_deg.value_or(l.elevation_deg);
  l.rail_length_m = in.rail_length_m.value_or(l.rail_length_m);
  if (!s.models.wind_altitude_m.empty())
    l.wind = Wind(s.models.wind_altitude_m, s.models.wind_table_m_s);
  else if (in.wind_speed_m_s)
    l.wind = Wind(*in.wind_speed_m_s);
  if (!in.normal_force_slope_per_rad)
    return;
  PitchStability p;
  p.normal_force_slope_per_rad = *in.normal_force_slope_per_rad;
  p.static_margin_cal = in.static_margin_cal.value();
  p.pitch_damping_m2 = in.pitch_damping_m2.value();
  p.pitch_inertia_kg_m2 = in.pitch_inertia_kg_m2.value();
  p.propellant_gyration_m2 = cylinder_gyration_m2(
      in.motor_diameter_m ? *in.motor_diameter_m : s.models.motor_diameter_m.value(),
      in.motor_length_m ? *in.motor_length_m : s.models.motor_length_m.value());
  l.stability = p;
}

void derive_solver(const CaseInputs& in, SolverSettings& solver) {
  solver.intervals = static_cast<int>(in.intervals.value());
  solver.correction.phi_r = in.phi_r.value();
  solver.correction.c_a = in.c_a.value();
  solver.search.xtol_rel = in.xtol_rel.value();
}

}  // namespace

AirState standard_air_at_launch(double launch_altitude_m) {
  return UsStandardAtmosphere1976(launch_altitude_m).at(0.0);
}

CaseSpec case_spec_from(const CaseInputs& inputs, const ModelSpec& models) {
  CaseSpec s;
  s.models = models;
  derive_model_parameters(inputs, s.models);
  derive_vehicle(inputs, s);
  derive_air(inputs, s);
  derive_engine(inputs, s);
  derive_gravity(inputs, s);
  derive_solver(inputs, s.solver);
  derive_launch(inputs, s);
  return s;
}

}  // namespace apogee

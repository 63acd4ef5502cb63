#pragma once
// A case's inputs as the spec states them, one value per numeric leaf in the leaf's own units
// (atm or Pa, Isp in s, M in kg/kmol), and the derivation of the case (CaseSpec, SI) from them:
// the launch and burnout masses, the air at launch, the jet velocity (given, c = Isp g0, the
// motor's, the chamber's ideal expansion or the design-exit nozzle's) and g at launch.

#include <optional>

#include "apogee/case/case_spec.hpp"
#include "apogee/models/atmosphere.hpp"

namespace apogee {

//! The value of each numeric leaf of one case (docs/reference/spec.md); empty when the spec
//! neither gives nor defaults it. Members are named by their keys, with the section's name in
//! front where two sections share a key (the air's, the motor's, the exhaust's gas constant).
//! The spec reader (io/spec.hpp) fills them after validation: the derivation trusts the
//! alternatives to be complete (a mass ratio or a propellant mass, ...) and the values in range.
struct CaseInputs {
  // vehicle
  std::optional<double> dry_mass_kg, mass_ratio, propellant_mass_kg, diameter_m, drag_coefficient;
  std::optional<double> max_acceleration_g, max_dynamic_pressure_Pa;
  // engine
  std::optional<double> jet_velocity_m_s, isp_s, chamber_temperature_K, chamber_pressure_atm;
  std::optional<double> chamber_pressure_Pa, gamma, jet_gas_constant_J_kgK, molar_mass_kg_kmol;
  std::optional<double> max_thrust_to_weight, motor_propellant_mass_kg, motor_mass_kg;
  std::optional<double> exit_pressure_atm, exit_pressure_Pa;
  // atmosphere
  std::optional<double> air_density_kg_m3, air_temperature_K, air_pressure_atm, air_pressure_Pa;
  std::optional<double> air_gas_constant_J_kgK, scale_height_m, launch_altitude_m;
  // gravity
  std::optional<double> gravity_m_s2, surface_gravity_m_s2, planet_radius_m;
  // solver
  std::optional<double> intervals, phi_r, c_a, xtol_rel, rtol, atol_m;
  // the launch, the wind, the stability of the rocket and the propellant's size
  // (docs/theory/plane.md)
  std::optional<double> elevation_deg, rail_length_m, wind_speed_m_s;
  std::optional<double> normal_force_slope_per_rad, static_margin_cal, pitch_damping_m2;
  std::optional<double> pitch_inertia_kg_m2, motor_diameter_m, motor_length_m;
};

//! The case of `inputs` flying `models` (the model choices, the Cd table and the motor's curve;
//! its numeric parameters are replaced by those of `inputs` given). Every model's launch
//! values are the model's own at launch (CaseSpec::models).
//! @throw std::bad_optional_access when an input the case needs is missing.
CaseSpec case_spec_from(const CaseInputs& inputs, const ModelSpec& models);

//! The air at launch of the U.S. Standard Atmosphere 1976 flown from the geometric altitude
//! `launch_altitude_m`: the case's air with that model (the spec reader's rule that the chamber
//! pressure exceed the ambient one reads it too). @throw std::invalid_argument outside
//! [-5 km, 1000 km).
AirState standard_air_at_launch(double launch_altitude_m);

}  // namespace apogee

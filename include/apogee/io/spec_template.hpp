#pragma once
// Starting specs (`apogee init`, docs/reference/cli.md): a small rocket on a motor file, or a
// liquid concept given by its Isp, each a valid spec that runs as it is, what was guessed said
// in its description.

#include <string>

#include <nlohmann/json.hpp>

namespace apogee {

//! The liquid concept's guesses: a 100 km class rocket of 50 kg dry, mass ratio 4, 0.2 m across,
//! Cd 0.4, thrust at most 5 launch weights, in U.S. 1976 air under inverse-square gravity.
struct LiquidConcept {
  double dry_mass_kg = 50, mass_ratio = 4, diameter_m = 0.2, drag_coefficient = 0.4;
  double max_thrust_to_weight = 5;
};
//! The motor rocket's guesses: an airframe this many times the motor's diameter, as heavy
//! without its motor as the loaded motor, Cd 0.5, U.S. 1976 air from sea level.
struct MotorRocket {
  double diameter_per_motor_diameter = 1.35, dry_mass_per_motor_mass = 1.0;
  double drag_coefficient = 0.5;
};

//! A liquid concept of Isp `isp_s` (s).
nlohmann::ordered_json liquid_concept_spec(double isp_s, const LiquidConcept& guess = {});
//! A rocket on the motor file at `motor_path` (a RASP .eng, which gives the diameter and masses;
//! a CSV curve needs engine.propellant_mass_kg and engine.motor_mass_kg, which it cannot guess),
//! written into the spec as `path_in_spec` (relative to the spec's folder).
//! @throw SpecError naming the file: unreadable, a broken rule, or not a .eng file.
nlohmann::ordered_json motor_rocket_spec(const std::string& motor_path,
                                         const std::string& path_in_spec,
                                         const MotorRocket& guess = {});

}  // namespace apogee

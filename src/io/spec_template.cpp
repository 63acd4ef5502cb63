// Starting specs for `apogee init` (include/apogee/io/spec_template.hpp).

#include "apogee/io/spec_template.hpp"

#include <cmath>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/io/input_file.hpp"
#include "apogee/io/motor_file.hpp"
#include "spec_schema.hpp"

namespace apogee {

using nlohmann::ordered_json;

ordered_json liquid_concept_spec(double isp_s, const LiquidConcept& g) {
  ordered_json spec;
  spec["description"] = fmt::format(
      "a liquid concept (apogee init): {} kg dry, mass ratio {}, {} m across, Cd {}, Isp {} s, "
      "thrust at most {} launch weights; edit vehicle.* and engine.* to your design",
      g.dry_mass_kg, g.mass_ratio, g.diameter_m, g.drag_coefficient, isp_s, g.max_thrust_to_weight);
  spec["vehicle"] = {{"dry_mass_kg", g.dry_mass_kg},
                     {"mass_ratio", g.mass_ratio},
                     {"diameter_m", g.diameter_m},
                     {"drag_coefficient", g.drag_coefficient}};
  spec["engine"] = {{"isp_s", isp_s}, {"max_thrust_to_weight", g.max_thrust_to_weight}};
  spec["atmosphere"] = {{"model", "us1976"}, {"launch_altitude_m", 0}};
  spec["gravity"] = {{"model", "inverse_square"}};
  return spec;
}

ordered_json motor_rocket_spec(const std::string& motor_path, const std::string& path_in_spec,
                               const MotorRocket& g) {
  const std::string shown = quoted_text(motor_path);
  if (motor_file_format(motor_path) != "eng") {
    throw SpecError(shown, "", "",
                    "apogee init needs a RASP .eng file (it gives the motor's diameter and "
                    "masses); for a CSV curve write the spec by hand (README \"Real motors\")");
  }
  const MotorFile m = parse_motor_file(
      read_input_file(motor_path, "a motor file", kMaxMotorFileBytes), "eng", shown);
  // Whole millimetres: 1.35 x 75 mm is 101 mm, a 4-inch airframe.
  const double diameter_m = std::round(g.diameter_per_motor_diameter * *m.diameter_m * 1000) / 1000;
  const double dry_kg = std::round(g.dry_mass_per_motor_mass * *m.total_mass_kg * 1000) / 1000;
  ordered_json spec;
  spec["description"] = fmt::format(
      "a rocket on the {} {} (apogee init): {} m across ({} x the motor's {} mm), {} kg without "
      "its motor (the loaded motor's mass), Cd {}; edit vehicle.* to your rocket",
      m.maker, m.name, diameter_m, g.diameter_per_motor_diameter, *m.diameter_m * 1000, dry_kg,
      g.drag_coefficient);
  spec["vehicle"] = {{"dry_mass_kg", dry_kg},
                     {"diameter_m", diameter_m},
                     {"drag_coefficient", g.drag_coefficient}};
  spec["engine"] = {{spec_reader::leaf(spec_reader::TextLeaf::kThrustCurve).key, path_in_spec}};
  spec["atmosphere"] = {{"model", "us1976"}, {"launch_altitude_m", 0}};
  spec["gravity"] = {{"model", "inverse_square"}};
  return spec;
}

}  // namespace apogee

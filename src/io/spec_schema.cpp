// The spec's schema (spec_schema.hpp): the table of leaves, their rules and defaults, the
// sections, and the questions the reader asks of them.

#include "spec_schema.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

#include "apogee/io/spec.hpp"
#include "apogee/models/us1976.hpp"
#include "spec_reader.hpp"

namespace apogee {
namespace spec_reader {
namespace {

using In = CaseInputs;

double int_default(int SolverSettings::*member) {
  return SolverSettings{}.*member;
}

constexpr const char* kAtmosphereModels[] = {"constant", "exponential", "us1976"};
constexpr const char* kGravityModels[] = {"constant", "inverse_square"};
// How the optimal program is found (docs/reference/optimal.md): the necessary conditions,
// the direct method, or both (the direct one as a check).
constexpr const char* kOptimalMethods[] = {"indirect", "direct", "both"};

// Schema order = sweep order (docs/reference/spec.md, whose table says what each leaf means).
constexpr LeafDef kLeaves[] = {
    {"vehicle", "dry_mass_kg", &In::dry_mass_kg, Rule::kPositive},
    {"vehicle", "mass_ratio", &In::mass_ratio, Rule::kGreaterThanOne},
    {"vehicle", "propellant_mass_kg", &In::propellant_mass_kg, Rule::kPositive},
    {"vehicle", "diameter_m", &In::diameter_m, Rule::kPositive},
    {"vehicle", "drag_coefficient", &In::drag_coefficient, Rule::kNonNegative},
    {"vehicle", "max_acceleration_g", &In::max_acceleration_g, Rule::kGreaterThanOne},
    {"vehicle", "max_dynamic_pressure_Pa", &In::max_dynamic_pressure_Pa, Rule::kPositive},
    {"engine", "jet_velocity_m_s", &In::jet_velocity_m_s, Rule::kPositive},
    {"engine", "isp_s", &In::isp_s, Rule::kPositive},
    {"engine", "chamber_temperature_K", &In::chamber_temperature_K, Rule::kPositive},
    {"engine", "chamber_pressure_atm", &In::chamber_pressure_atm, Rule::kPositive},
    {"engine", "chamber_pressure_Pa", &In::chamber_pressure_Pa, Rule::kPositive},
    {"engine", "gamma", &In::gamma, Rule::kGreaterThanOne, [] { return PaperDefaults{}.gamma; },
     [](const Shape& s) { return !s.direct_jet; }},
    {"engine", "gas_constant_J_kgK", &In::jet_gas_constant_J_kgK, Rule::kPositive,
     [] { return PaperDefaults{}.jet_gas_constant_J_kgK; },
     [](const Shape& s) { return !s.direct_jet && !s.has_molar_mass; }},
    {"engine", "molar_mass_kg_kmol", &In::molar_mass_kg_kmol, Rule::kPositive},
    {"engine", "max_thrust_to_weight", &In::max_thrust_to_weight, Rule::kGreaterThanOne},
    {"engine", "propellant_mass_kg", &In::motor_propellant_mass_kg, Rule::kPositive},
    {"engine", "motor_mass_kg", &In::motor_mass_kg, Rule::kPositive},
    {"atmosphere", "density_kg_m3", &In::air_density_kg_m3, Rule::kPositive},
    {"atmosphere", "temperature_K", &In::air_temperature_K, Rule::kPositive},
    {"atmosphere", "pressure_atm", &In::air_pressure_atm, Rule::kPositive},
    {"atmosphere", "pressure_Pa", &In::air_pressure_Pa, Rule::kPositive},
    {"atmosphere", "gas_constant_J_kgK", &In::air_gas_constant_J_kgK, Rule::kPositive,
     [] { return PaperDefaults{}.air_gas_constant_J_kgK; },
     [](const Shape& s) { return s.has_temperature; }},
    {"engine", "exit_pressure_atm", &In::exit_pressure_atm, Rule::kPositive},
    {"engine", "exit_pressure_Pa", &In::exit_pressure_Pa, Rule::kPositive},
    {"atmosphere", "scale_height_m", &In::scale_height_m, Rule::kPositive,
     [] { return ModelSpec{}.scale_height_m; }, [](const Shape& s) { return s.exponential; }},
    {"atmosphere", "launch_altitude_m", &In::launch_altitude_m, Rule::kLaunchAltitude,
     [] { return ModelSpec{}.launch_altitude_m; }, [](const Shape& s) { return s.us1976; }},
    {"", "gravity_m_s2", &In::gravity_m_s2, Rule::kPositive,
     [] { return PaperDefaults{}.gravity_m_s2; },
     [](const Shape& s) { return !s.gravity_section; }},
    {"gravity", "surface_m_s2", &In::surface_gravity_m_s2, Rule::kPositive,
     [] { return ModelSpec{}.surface_gravity_m_s2; },
     [](const Shape& s) { return s.gravity_section; }},
    {"gravity", "radius_m", &In::planet_radius_m, Rule::kPositive,
     [] { return ModelSpec{}.planet_radius_m; }, [](const Shape& s) { return s.inverse_square; }},
    {"solver", "intervals", &In::intervals, Rule::kIntervals,
     [] { return int_default(&SolverSettings::intervals); }, always},
    {"solver", "phi_r", &In::phi_r, Rule::kFraction,
     [] { return SolverSettings{}.correction.phi_r; }, always},
    {"solver", "c_a", &In::c_a, Rule::kNonNegative, [] { return SolverSettings{}.correction.c_a; },
     always},
    {"solver", "xtol_rel", &In::xtol_rel, Rule::kTolerance,
     [] { return SolverSettings{}.search.xtol_rel; }, always},
    {"solver", "rtol", &In::rtol, Rule::kOdeRtol, [] { return ModelSpec{}.rtol; },
     [](const Shape& s) { return !s.paper || s.thrust_curve; }},
    {"solver", "atol_m", &In::atol_m, Rule::kOdeAtol, [] { return ModelSpec{}.atol; },
     [](const Shape& s) { return !s.paper || s.thrust_curve; }},
    // The flight from an inclined rail in wind (docs/theory/plane.md).
    {"launch", "elevation_deg", &In::elevation_deg, Rule::kElevation,
     [] { return LaunchSpec{}.elevation_deg; }, [](const Shape& s) { return s.plane; }},
    {"launch", "rail_length_m", &In::rail_length_m, Rule::kNonNegative,
     [] { return LaunchSpec{}.rail_length_m; }, [](const Shape& s) { return s.plane; }},
    {"wind", "speed_m_s", &In::wind_speed_m_s, Rule::kFinite},
    {"vehicle", "normal_force_slope_per_rad", &In::normal_force_slope_per_rad, Rule::kPositive},
    {"vehicle", "static_margin_cal", &In::static_margin_cal, Rule::kPositive},
    {"vehicle", "pitch_damping_m2", &In::pitch_damping_m2, Rule::kNonNegative},
    {"vehicle", "pitch_inertia_kg_m2", &In::pitch_inertia_kg_m2, Rule::kPositive},
    {"engine", "motor_diameter_m", &In::motor_diameter_m, Rule::kPositive},
    {"engine", "motor_length_m", &In::motor_length_m, Rule::kPositive},
    // Model names (docs/reference/models.md); the first choice is the default.
    {.section = "atmosphere",
     .key = "model",
     .type = Type::kModelName,
     .text = TextLeaf::kAtmosphereModel,
     .choices = kAtmosphereModels},
    {.section = "gravity",
     .key = "model",
     .type = Type::kModelName,
     .text = TextLeaf::kGravityModel,
     .choices = kGravityModels},
    {.section = "solver",
     .key = "optimal_method",
     .type = Type::kModelName,
     .text = TextLeaf::kOptimalMethod,
     .choices = kOptimalMethods},
    // A motor file (docs/reference/motors.md).
    {.section = "engine",
     .key = "thrust_curve",
     .type = Type::kFile,
     .text = TextLeaf::kThrustCurve},
};

// Every member of CaseInputs is the value of exactly one numeric leaf, and the numbers come first.
constexpr bool numbers_are_the_case_inputs() {
  constexpr std::size_t members = sizeof(CaseInputs) / sizeof(std::optional<double>);
  std::size_t numbers = 0;
  for (std::size_t i = 0; i < std::size(kLeaves); ++i) {
    const bool number = kLeaves[i].type == Type::kNumber;
    if (number != (kLeaves[i].input != nullptr) || (number && i != numbers))
      return false;
    for (std::size_t j = 0; number && j < i; ++j) {
      if (kLeaves[j].input == kLeaves[i].input)
        return false;
    }
    numbers += number ? 1 : 0;
  }
  return numbers == members;
}
static_assert(numbers_are_the_case_inputs());

constexpr SectionDef kSections[] = {{"vehicle", true},  {"engine", true},  {"atmosphere", true},
                                    {"gravity", false}, {"solver", false}, {"launch", false},
                                    {"wind", false}};
// Top-level keys that are no leaves and no sections.
constexpr const char* kTopLevelText[] = {"description"};

const char* rule_text(Rule r) {
  switch (r) {
    case Rule::kPositive:
      return "must be > 0";
    case Rule::kNonNegative:
      return "must be >= 0";
    case Rule::kGreaterThanOne:
      return "must be > 1";
    case Rule::kIntervals:
      return "must be a whole number from 2 to 100000000";
    case Rule::kFraction:
      return "must be in (0, 1]";
    case Rule::kTolerance:
      return "must be in [1e-15, 1e-2]";
    case Rule::kOdeRtol:
      return "must be in [1e-13, 1e-3]";
    case Rule::kOdeAtol:
      return "must be in [1e-13, 1]";
    case Rule::kLaunchAltitude:
      return "must be in [-5000, 1000000) m, the range of the U.S. Standard Atmosphere 1976";
    case Rule::kElevation:
      return "must be in (0, 90] degrees from the horizontal";
    case Rule::kFinite:
      return "must be a finite number";
  }
  return "";
}

}  // namespace

std::string LeafDef::path() const {
  return *section ? fmt::format("{}.{}", section, key) : std::string(key);
}

std::string LeafDef::pointer() const {
  return pointer_of(path());
}

std::string LeafDef::rule_broken() const {
  return fmt::format("{} {}", key, rule_text(rule));
}

std::span<const LeafDef> schema_leaves() {
  return kLeaves;
}

const LeafDef& leaf(Input input) {
  for (const auto& d : kLeaves) {
    if (d.input == input)
      return d;
  }
  throw std::logic_error("spec schema: a CaseInputs member without its leaf");
}

const LeafDef& leaf(TextLeaf text) {
  for (const auto& d : kLeaves) {
    if (d.text == text)
      return d;
  }
  throw std::logic_error("spec schema: a text leaf without its row");
}

const LeafDef* numeric_leaf(const std::string& path) {
  for (const auto& d : kLeaves) {
    if (d.type == Type::kNumber && d.path() == path)
      return &d;
  }
  return nullptr;
}

bool satisfies(Rule r, double x) {
  const bool whole = std::floor(x) == x && x >= 2.0 && x <= 1e8;
  switch (r) {
    case Rule::kPositive:
      return x > 0.0;
    case Rule::kNonNegative:
      return x >= 0.0;
    case Rule::kGreaterThanOne:
      return x > 1.0;
    case Rule::kIntervals:
      return whole;
    case Rule::kFraction:
      return x > 0.0 && x <= 1.0;
    case Rule::kTolerance:
      return x >= 1e-15 && x <= 1e-2;
    case Rule::kOdeRtol:
      return x >= 1e-13 && x <= 1e-3;
    case Rule::kOdeAtol:
      return x >= 1e-13 && x <= 1.0;
    case Rule::kLaunchAltitude:
      return x >= us1976::kMinAltitude && x < us1976::kMaxAltitude;
    case Rule::kElevation:
      return x > 0.0 && x <= 90.0;
    case Rule::kFinite:
      return std::isfinite(x);
  }
  return false;
}

std::span<const SectionDef> schema_sections() {
  return kSections;
}

bool is_section(const std::string& name) {
  return std::any_of(std::begin(kSections), std::end(kSections),
                     [&](const SectionDef& s) { return name == s.name; });
}

bool is_top_level_text(const std::string& name) {
  return std::find(std::begin(kTopLevelText), std::end(kTopLevelText), name) !=
         std::end(kTopLevelText);
}

bool is_leaf(const std::string& section, const std::string& key) {
  return std::any_of(std::begin(kLeaves), std::end(kLeaves),
                     [&](const LeafDef& d) { return section == d.section && key == d.key; });
}

std::vector<std::string> section_keys(const std::string& section) {
  std::vector<std::string> keys;
  for (const auto& d : kLeaves) {
    if (section == d.section)
      keys.emplace_back(d.key);
  }
  if (section.empty()) {
    const auto more = top_level_names();
    keys.insert(keys.end(), more.begin(), more.end());
  }
  return keys;
}

std::vector<std::string> leaf_paths() {
  std::vector<std::string> paths;
  for (const auto& d : kLeaves)
    paths.push_back(d.path());
  return paths;
}

std::vector<std::string> top_level_text_names() {
  return {std::begin(kTopLevelText), std::end(kTopLevelText)};
}

std::vector<std::string> top_level_names() {
  std::vector<std::string> names;
  for (const auto& s : kSections)
    names.emplace_back(s.name);
  const auto text = top_level_text_names();
  names.insert(names.end(), text.begin(), text.end());
  return names;
}

std::optional<std::string> retired_key_rule(const std::string& path) {
  if (path == "solver.simpson_panels") {
    return std::string(
        "no longer a setting: h_r and the Eq. 20b integrals use 20-node Gauss-Legendre "
        "quadrature, exact to round-off (docs/theory/derivation.md §3.5); remove the key");
  }
  return std::nullopt;
}

}  // namespace spec_reader

std::optional<double> spec_default(const std::string& path) {
  const spec_reader::LeafDef* d = spec_reader::numeric_leaf(path);
  if (d != nullptr && d->default_value != nullptr)
    return d->default_value();
  return std::nullopt;
}

}  // namespace apogee

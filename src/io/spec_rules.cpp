// The spec's cross-field rules as tables: which keys go together (checked on the document,
// before the leaves are read) and which values must hold between leaves in every case. Rules
// name a numeric leaf by its CaseInputs member, the schema (spec_schema.hpp) its path.

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/units.hpp"
#include "spec_reader.hpp"

namespace apogee::spec_reader {
namespace {

using In = CaseInputs;

// ---- rules between the keys present ---------------------------------------------------------

// A key a rule names: a numeric leaf, or a section ("": the document itself).
struct Field {
  Field(Input leaf_input) : input(leaf_input) {}
  Field(const char* section_name) : section(section_name) {}

  Input input = nullptr;
  const char* section = "";

  std::string path() const { return input != nullptr ? leaf(input).path() : section; }
  std::string pointer() const { return (input != nullptr || *section) ? pointer_of(path()) : ""; }
};

enum class Check {
  kRequireSections,  // every required section of the schema present
  kRequire,          // every field present
  kAnyOf,            // at least one field present
  kExactlyOne,       // one of the two fields, not both, not neither
  kAtMostOne,        // not both fields
  kForbid,           // no field present (the message says why)
};

struct CrossRule {
  const char* name;
  bool (*applies)(const Shape&);
  Check check;
  std::vector<Field> fields;
  std::string message;                          // "": the check's own wording, naming the fields
  std::optional<Field> pointer = std::nullopt;  // where the message points; empty: the fields'
                                                // section
  std::vector<Field> blame = {};                // keys whose --set is blamed; empty: the fields
};

const char* const kUs1976DefinesTheAir =
    "the U.S. Standard Atmosphere 1976 defines the air at every altitude; remove it or choose "
    "another atmosphere \"model\"";
const char* const kOnlyWithChamber =
    "applies only to a jet velocity computed from the chamber state; remove it or remove "
    "\"jet_velocity_m_s\"";
const char* const kIspNotChamber =
    "applies only to a jet velocity computed from the chamber state; remove it or remove "
    "\"isp_s\"";
const char* const kMotorGivesTheJet =
    "the thrust curve gives the exhaust velocity (c = total impulse / propellant mass); remove "
    "it or remove \"thrust_curve\"";

// In the order checked: the first rule broken is the one reported.
const CrossRule kCrossRules[] = {
    {"one gravity",
     always,
     Check::kAtMostOne,
     {&In::gravity_m_s2, "gravity"},
     "give exactly one of \"gravity_m_s2\" and the \"gravity\" section, not both",
     Field(""),
     {&In::gravity_m_s2, &In::surface_gravity_m_s2}},
    {"radius only with inverse-square gravity",
     [](const Shape& s) { return !s.inverse_square; },
     Check::kForbid,
     {&In::planet_radius_m},
     "applies only to \"model\": \"inverse_square\""},
    {"scale height only with the exponential atmosphere",
     [](const Shape& s) { return !s.exponential; },
     Check::kForbid,
     {&In::scale_height_m},
     "applies only to \"model\": \"exponential\""},
    {"launch altitude only with the standard atmosphere",
     [](const Shape& s) { return !s.us1976; },
     Check::kForbid,
     {&In::launch_altitude_m},
     "applies only to \"model\": \"us1976\" (the other atmospheres are given by their state at "
     "the launch site)"},
    {"the standard atmosphere defines the air",
     [](const Shape& s) { return s.us1976; },
     Check::kForbid,
     {&In::air_density_kg_m3, &In::air_temperature_K, &In::air_pressure_atm, &In::air_pressure_Pa,
      &In::air_gas_constant_J_kgK},
     kUs1976DefinesTheAir},
    {"one exit pressure",
     always,
     Check::kAtMostOne,
     {&In::exit_pressure_atm, &In::exit_pressure_Pa},
     ""},
    {"required sections", always, Check::kRequireSections, {}, ""},
    {"a motor gives the propellant",
     [](const Shape& s) { return s.thrust_curve; },
     Check::kForbid,
     {&In::mass_ratio, &In::propellant_mass_kg},
     "the motor gives the propellant (dry_mass_kg is the rocket without its motor); remove it or "
     "remove \"engine.thrust_curve\""},
    {"a motor gives the exhaust velocity",
     [](const Shape& s) { return s.thrust_curve; },
     Check::kForbid,
     {&In::jet_velocity_m_s, &In::isp_s, &In::chamber_temperature_K, &In::chamber_pressure_atm,
      &In::chamber_pressure_Pa, &In::gamma, &In::jet_gas_constant_J_kgK, &In::molar_mass_kg_kmol,
      &In::exit_pressure_atm, &In::exit_pressure_Pa},
     kMotorGivesTheJet},
    {"a .eng file gives the motor's masses",
     [](const Shape& s) { return s.eng_motor; },
     Check::kForbid,
     {&In::motor_propellant_mass_kg, &In::motor_mass_kg},
     "the .eng file's header gives the motor's masses; remove it (or give the curve as a CSV)"},
    {"a thrust curve CSV needs the motor's masses",
     [](const Shape& s) { return s.thrust_curve && !s.eng_motor; },
     Check::kRequire,
     {&In::motor_propellant_mass_kg, &In::motor_mass_kg},
     "missing required key: a thrust curve CSV needs the motor's \"propellant_mass_kg\" and "
     "\"motor_mass_kg\" (loaded) in \"engine\""},
    {"motor masses only with a thrust curve",
     [](const Shape& s) { return !s.thrust_curve; },
     Check::kForbid,
     {&In::motor_propellant_mass_kg, &In::motor_mass_kg},
     "applies only to a motor given as a thrust curve CSV (\"thrust_curve\"); the rocket's "
     "propellant is \"vehicle.propellant_mass_kg\" or \"mass_ratio\""},
    {"one jet velocity", always, Check::kAtMostOne, {&In::jet_velocity_m_s, &In::isp_s}, ""},
    {"one exhaust gas constant",
     always,
     Check::kAtMostOne,
     {&In::jet_gas_constant_J_kgK, &In::molar_mass_kg_kmol},
     ""},
    {"dry mass", always, Check::kRequire, {&In::dry_mass_kg}, ""},
    {"launch mass",
     [](const Shape& s) { return !s.thrust_curve; },
     Check::kExactlyOne,
     {&In::mass_ratio, &In::propellant_mass_kg},
     ""},
    {"diameter", always, Check::kRequire, {&In::diameter_m}, ""},
    {"drag coefficient", always, Check::kRequire, {&In::drag_coefficient}, ""},
    {"jet velocity or chamber state",
     [](const Shape& s) { return s.direct_jet && !s.isp; },
     Check::kForbid,
     {&In::chamber_temperature_K, &In::chamber_pressure_atm, &In::chamber_pressure_Pa, &In::gamma,
      &In::jet_gas_constant_J_kgK, &In::molar_mass_kg_kmol, &In::exit_pressure_atm,
      &In::exit_pressure_Pa},
     kOnlyWithChamber},
    {"specific impulse or chamber state",
     [](const Shape& s) { return s.isp; },
     Check::kForbid,
     {&In::chamber_temperature_K, &In::chamber_pressure_atm, &In::chamber_pressure_Pa, &In::gamma,
      &In::jet_gas_constant_J_kgK, &In::molar_mass_kg_kmol, &In::exit_pressure_atm,
      &In::exit_pressure_Pa},
     kIspNotChamber},
    {"chamber temperature",
     [](const Shape& s) { return !s.direct_jet; },
     Check::kRequire,
     {&In::chamber_temperature_K},
     "missing required key: give \"jet_velocity_m_s\", \"isp_s\", a \"thrust_curve\" or the "
     "chamber state (\"chamber_temperature_K\" and \"chamber_pressure_atm\" or \"_Pa\")"},
    {"chamber pressure",
     [](const Shape& s) { return !s.direct_jet; },
     Check::kExactlyOne,
     {&In::chamber_pressure_atm, &In::chamber_pressure_Pa},
     ""},
    {"one ambient pressure",
     always,
     Check::kAtMostOne,
     {&In::air_pressure_atm, &In::air_pressure_Pa},
     ""},
    {"density or temperature",
     [](const Shape& s) { return !s.us1976; },
     Check::kExactlyOne,
     {&In::air_density_kg_m3, &In::air_temperature_K},
     ""},
    {"a Cd table needs the speed of sound",
     [](const Shape& s) { return !s.us1976 && s.cd_table; },
     Check::kAnyOf,
     {&In::air_pressure_atm, &In::air_pressure_Pa},
     "a Cd(Mach) table needs the speed of sound: give the air's pressure "
     "(\"atmosphere.pressure_atm\" or \"pressure_Pa\")",
     &In::drag_coefficient,
     {&In::drag_coefficient}},
    {"gas constant only with a temperature",
     [](const Shape& s) { return !s.us1976 && s.has_density; },
     Check::kForbid,
     {&In::air_gas_constant_J_kgK},
     "applies only to a density computed from temperature and pressure"},
    {"the ideal expansion needs the ambient pressure",
     [](const Shape& s) { return !s.us1976 && s.has_density && !s.direct_jet; },
     Check::kAnyOf,
     {&In::air_pressure_atm, &In::air_pressure_Pa},
     "missing required key: the ideal expansion of the jet needs the ambient pressure "
     "(\"pressure_atm\" or \"pressure_Pa\")"},
    {"the stability keys together",
     [](const Shape& s) { return s.stability; },
     Check::kRequire,
     {&In::normal_force_slope_per_rad, &In::static_margin_cal, &In::pitch_damping_m2,
      &In::pitch_inertia_kg_m2},
     "missing required key: the rocket's stability is four keys of \"vehicle\", "
     "\"normal_force_slope_per_rad\", \"static_margin_cal\", \"pitch_damping_m2\" and "
     "\"pitch_inertia_kg_m2\" (docs/theory/plane.md)"},
    {"wind needs the stability keys",
     [](const Shape& s) { return s.windy && !s.stability; },
     Check::kRequire,
     {&In::normal_force_slope_per_rad, &In::static_margin_cal, &In::pitch_damping_m2,
      &In::pitch_inertia_kg_m2},
     "missing required key: a flight in wind needs the rocket's stability "
     "(\"vehicle.normal_force_slope_per_rad\", \"static_margin_cal\", \"pitch_damping_m2\", "
     "\"pitch_inertia_kg_m2\"): a point mass would drift downwind where a finned rocket turns "
     "into the wind (docs/theory/plane.md)",
     &In::wind_speed_m_s,
     {&In::wind_speed_m_s}},
    {"a .eng file gives the motor's size",
     [](const Shape& s) { return s.eng_motor; },
     Check::kForbid,
     {&In::motor_diameter_m, &In::motor_length_m},
     "the .eng file's header gives the motor's diameter and length; remove it"},
    {"the pitch inertia needs the propellant's size",
     [](const Shape& s) { return s.stability && !s.eng_motor; },
     Check::kRequire,
     {&In::motor_diameter_m, &In::motor_length_m},
     "missing required key: the rocket's pitch inertia needs the propellant's size, a solid "
     "cylinder: \"engine.motor_diameter_m\" and \"engine.motor_length_m\" (a .eng motor's "
     "header gives them)"},
    {"the density needs the pressure",
     [](const Shape& s) { return !s.us1976 && !s.has_density; },
     Check::kExactlyOne,
     {&In::air_pressure_atm, &In::air_pressure_Pa},
     ""},
};

std::string key_of(const Field& field) {
  return field.input != nullptr ? leaf(field.input).key : field.section;
}

std::string section_pointer(const Field& field) {
  const char* section = field.input != nullptr ? leaf(field.input).section : "";
  return *section ? fmt::format("/{}", section) : std::string();
}

struct Violation {
  std::string source, pointer, value, rule;
};

// A check of presence broken by a missing field (`missing`) or by one too many (not `missing`).
Violation broken(const Reader& r, const CrossRule& rule, bool missing, const std::string& wording) {
  std::vector<std::string> blamed;
  for (const auto& f : rule.blame.empty() && !missing ? rule.fields : rule.blame)
    blamed.push_back(f.pointer());
  return {blamed.empty() ? r.source : r.blame(blamed),
          rule.pointer ? rule.pointer->pointer() : section_pointer(rule.fields.front()), "",
          rule.message.empty() ? wording : rule.message};
}

std::optional<Violation> violation(const Reader& r, const CrossRule& rule) {
  const auto& f = rule.fields;
  std::size_t count = 0;
  for (const auto& field : f)
    count += r.present(field.path()) ? 1 : 0;
  switch (rule.check) {
    case Check::kRequireSections:
      for (const auto& section : schema_sections()) {
        if (section.required && !r.present(section.name))
          return Violation{r.source, "", "",
                           fmt::format("missing required section \"{}\"", section.name)};
      }
      return std::nullopt;
    case Check::kRequire:
      for (const auto& field : f) {
        if (!r.present(field.path()))
          return broken(r, rule, true, fmt::format("missing required key \"{}\"", key_of(field)));
      }
      return std::nullopt;
    case Check::kForbid:
      for (const auto& field : f) {
        if (r.present(field.path()))
          return Violation{r.source_of(field.pointer()), field.pointer(), "", rule.message};
      }
      return std::nullopt;
    case Check::kAnyOf:
    case Check::kExactlyOne:
    case Check::kAtMostOne:
      break;
  }
  if (count > 1 && rule.check != Check::kAnyOf) {
    return broken(
        r, rule, false,
        fmt::format("give exactly one of \"{}\" and \"{}\", not both", key_of(f[0]), key_of(f[1])));
  }
  if (count == 0 && rule.check != Check::kAtMostOne) {
    return broken(
        r, rule, true,
        fmt::format("missing required key: give \"{}\" or \"{}\"", key_of(f[0]), key_of(f[1])));
  }
  return std::nullopt;
}

// ---- rules between the values, in every case --------------------------------------------------

const Spec::Leaf* find_leaf(const std::vector<Spec::Leaf>& leaves, Input input) {
  for (const auto& l : leaves) {
    if (l.input == input)
      return &l;
  }
  return nullptr;
}

// The cases are the full cartesian product of the leaves, so a rule "a > b for every case"
// between two leaves holds exactly when min(a) > max(b): the check costs nothing per case.
struct Extremes {
  const std::vector<Spec::Leaf>& leaves;
  const ModelSpec& models;

  std::optional<double> of(Input input, bool want_max, double factor = 1.0) const {
    const Spec::Leaf* l = find_leaf(leaves, input);
    if (l == nullptr)
      return std::nullopt;
    return factor * (want_max ? *std::max_element(l->values.begin(), l->values.end())
                              : *std::min_element(l->values.begin(), l->values.end()));
  }
  // The first of an atm and a Pa leaf present, in Pa.
  std::optional<double> pressure(Input atm, Input pa, bool want_max) const {
    if (find_leaf(leaves, atm) != nullptr)
      return of(atm, want_max, units::kPascalPerAtmosphere);
    return of(pa, want_max);
  }
  const Spec::Leaf& first(Input a, Input b) const {
    const Spec::Leaf* l = find_leaf(leaves, a);
    return l != nullptr ? *l : *find_leaf(leaves, b);
  }
};

struct CaseRule {
  const char* name;
  std::optional<Violation> (*check)(const Extremes&);  // the message names the values
};

std::optional<Violation> exit_below_chamber(const Extremes& x) {
  const auto p_c_min = x.pressure(&In::chamber_pressure_atm, &In::chamber_pressure_Pa, false);
  const auto p_e_max = x.pressure(&In::exit_pressure_atm, &In::exit_pressure_Pa, true);
  if (!p_c_min || !p_e_max || *p_e_max < *p_c_min)
    return std::nullopt;
  const Spec::Leaf& leaf = x.first(&In::exit_pressure_atm, &In::exit_pressure_Pa);
  return Violation{
      leaf.source, leaf.pointer, fmt::format("{} Pa", *p_e_max),
      fmt::format("the exit pressure must be below the chamber pressure ({} Pa){}", *p_c_min,
                  leaf.values.size() > 1 ? " in every case of the sweep" : "")};
}

std::optional<Violation> chamber_above_ambient(const Extremes& x) {
  const auto p_c_min = x.pressure(&In::chamber_pressure_atm, &In::chamber_pressure_Pa, false);
  auto p_a_max = x.pressure(&In::air_pressure_atm, &In::air_pressure_Pa, true);
  if (x.models.atmosphere == AtmosphereModel::kUs1976) {
    // The standard's pressure at the lowest launch site.
    p_a_max = standard_air_at_launch(*x.of(&In::launch_altitude_m, false)).pressure_Pa;
  }
  if (!p_c_min || !p_a_max || *p_c_min > *p_a_max)
    return std::nullopt;
  const Spec::Leaf& leaf = x.first(&In::chamber_pressure_atm, &In::chamber_pressure_Pa);
  const Spec::Leaf* ambient = find_leaf(x.leaves, &In::air_pressure_atm);
  if (ambient == nullptr)
    ambient = find_leaf(x.leaves, &In::air_pressure_Pa);
  if (ambient == nullptr)
    ambient = find_leaf(x.leaves, &In::launch_altitude_m);
  const bool swept = leaf.values.size() > 1 || ambient->values.size() > 1;
  return Violation{leaf.source, leaf.pointer, fmt::format("{} Pa", *p_c_min),
                   fmt::format("the chamber pressure must exceed the ambient pressure ({} Pa){}",
                               *p_a_max, swept ? " in every case of the sweep" : "")};
}

std::optional<Violation> c_a_below_phi_r(const Extremes& x) {
  const auto c_a_max = x.of(&In::c_a, true);
  const auto phi_r_min = x.of(&In::phi_r, false);
  if (*c_a_max < *phi_r_min)
    return std::nullopt;
  const Spec::Leaf& leaf = *find_leaf(x.leaves, &In::c_a);
  return Violation{
      leaf.source, leaf.pointer, fmt::format("{}", *c_a_max),
      fmt::format("c_a must be below phi_r = {} so that phi of Eq. 11b stays > 0", *phi_r_min)};
}

std::optional<Violation> propellant_below_motor_mass(const Extremes& x) {
  const auto m_p_max = x.of(&In::motor_propellant_mass_kg, true);
  const auto m_total_min = x.of(&In::motor_mass_kg, false);
  if (!m_p_max || !m_total_min || *m_p_max < *m_total_min)
    return std::nullopt;
  const Spec::Leaf& leaf = *find_leaf(x.leaves, &In::motor_propellant_mass_kg);
  return Violation{leaf.source, leaf.pointer, fmt::format("{}", *m_p_max),
                   fmt::format("the propellant must weigh less than the loaded motor "
                               "(motor_mass_kg = {}){}",
                               *m_total_min, leaf.values.size() > 1 ? " in every case" : "")};
}

// In the order checked: the first rule broken is the one reported.
const CaseRule kCaseRules[] = {
    {"motor propellant below the motor mass", propellant_below_motor_mass},
    {"exit pressure below chamber pressure", exit_below_chamber},
    {"chamber pressure above ambient pressure", chamber_above_ambient},
    {"c_a below phi_r", c_a_below_phi_r},
};

}  // namespace

void check_cross_rules(const Reader& r, const Shape& shape) {
  for (const CrossRule& rule : kCrossRules) {
    if (!rule.applies(shape))
      continue;
    if (auto v = violation(r, rule))
      throw SpecError(v->source, v->pointer, v->value, v->rule);
  }
}

void check_case_rules(const std::vector<Spec::Leaf>& leaves, const ModelSpec& models) {
  const Extremes extremes{leaves, models};
  for (const CaseRule& rule : kCaseRules) {
    if (auto v = rule.check(extremes))
      throw SpecError(v->source, v->pointer, v->value, v->rule);
  }
}

}  // namespace apogee::spec_reader

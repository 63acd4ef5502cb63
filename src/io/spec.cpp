#include "apogee/io/spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>

#include <fmt/format.h>

#include "apogee/case/dispersion.hpp"
#include "apogee/core/error.hpp"
#include "apogee/core/units.hpp"
#include "apogee/io/input_file.hpp"
#include "apogee/io/motor_file.hpp"
#include "apogee/models/atmosphere.hpp"
#include "apogee/models/drag.hpp"
#include "apogee/models/gravity.hpp"
#include "apogee/models/thrust.hpp"
#include "apogee/models/us1976.hpp"
#include "spec_reader.hpp"

namespace apogee {

using nlohmann::ordered_json;
using spec_reader::escape_token;
using spec_reader::pointer_of;
using spec_reader::Reader;
using spec_reader::Shape;
using spec_reader::show;

// ---- the schema -------------------------------------------------------------------------------
namespace {

enum class Rule {
  kPositive,        // > 0
  kNonNegative,     // >= 0
  kGreaterThanOne,  // > 1
  kIntervals,       // integer in [2, 1e8]
  kFraction,        // in (0, 1]
  kTolerance,       // in [1e-15, 1e-2]
  kOdeRtol,         // in [1e-13, 1e-3]
  kOdeAtol,         // in [1e-13, 1]
  kLaunchAltitude,  // in [-5000, 1e6)
};

// A numeric leaf. Its default is read from the settings struct the leaf belongs to, and applies
// when the leaf is absent and `defaulted` holds for the spec's shape.
struct LeafDef {
  const char* section = "";  // "" for top-level keys
  const char* key = "";
  Rule rule = Rule::kPositive;
  double (*default_value)() = nullptr;  // nullptr: no default (required or optional)
  bool (*defaulted)(const Shape&) = nullptr;
};

bool always(const Shape& /*shape*/) {
  return true;
}
double int_default(int SolverSettings::*member) {
  return SolverSettings{}.*member;
}

// Schema order = sweep order (README "The rocket spec").
const LeafDef kLeaves[] = {
    {"vehicle", "dry_mass_kg", Rule::kPositive},
    {"vehicle", "mass_ratio", Rule::kGreaterThanOne},
    {"vehicle", "propellant_mass_kg", Rule::kPositive},
    {"vehicle", "diameter_m", Rule::kPositive},
    {"vehicle", "drag_coefficient", Rule::kNonNegative},
    {"vehicle", "max_acceleration_g", Rule::kGreaterThanOne},
    {"vehicle", "max_dynamic_pressure_Pa", Rule::kPositive},
    {"engine", "jet_velocity_m_s", Rule::kPositive},
    {"engine", "isp_s", Rule::kPositive},
    {"engine", "chamber_temperature_K", Rule::kPositive},
    {"engine", "chamber_pressure_atm", Rule::kPositive},
    {"engine", "chamber_pressure_Pa", Rule::kPositive},
    {"engine", "gamma", Rule::kGreaterThanOne, [] { return PaperDefaults{}.gamma; },
     [](const Shape& s) { return !s.direct_jet; }},
    {"engine", "gas_constant_J_kgK", Rule::kPositive,
     [] { return PaperDefaults{}.jet_gas_constant_J_kgK; },
     [](const Shape& s) { return !s.direct_jet && !s.has_molar_mass; }},
    {"engine", "molar_mass_kg_kmol", Rule::kPositive},
    {"engine", "max_thrust_to_weight", Rule::kGreaterThanOne},
    {"engine", "propellant_mass_kg", Rule::kPositive},
    {"engine", "motor_mass_kg", Rule::kPositive},
    {"atmosphere", "density_kg_m3", Rule::kPositive},
    {"atmosphere", "temperature_K", Rule::kPositive},
    {"atmosphere", "pressure_atm", Rule::kPositive},
    {"atmosphere", "pressure_Pa", Rule::kPositive},
    {"atmosphere", "gas_constant_J_kgK", Rule::kPositive,
     [] { return PaperDefaults{}.air_gas_constant_J_kgK; },
     [](const Shape& s) { return s.has_temperature; }},
    {"engine", "exit_pressure_atm", Rule::kPositive},
    {"engine", "exit_pressure_Pa", Rule::kPositive},
    {"atmosphere", "scale_height_m", Rule::kPositive, [] { return ModelSpec{}.scale_height_m; },
     [](const Shape& s) { return s.exponential; }},
    {"atmosphere", "launch_altitude_m", Rule::kLaunchAltitude,
     [] { return ModelSpec{}.launch_altitude_m; }, [](const Shape& s) { return s.us1976; }},
    {"", "gravity_m_s2", Rule::kPositive, [] { return PaperDefaults{}.gravity_m_s2; },
     [](const Shape& s) { return !s.gravity_section; }},
    {"gravity", "surface_m_s2", Rule::kPositive, [] { return ModelSpec{}.surface_gravity_m_s2; },
     [](const Shape& s) { return s.gravity_section; }},
    {"gravity", "radius_m", Rule::kPositive, [] { return ModelSpec{}.planet_radius_m; },
     [](const Shape& s) { return s.inverse_square; }},
    {"solver", "intervals", Rule::kIntervals,
     [] { return int_default(&SolverSettings::intervals); }, always},
    {"solver", "phi_r", Rule::kFraction, [] { return SolverSettings{}.correction.phi_r; }, always},
    {"solver", "c_a", Rule::kNonNegative, [] { return SolverSettings{}.correction.c_a; }, always},
    {"solver", "xtol_rel", Rule::kTolerance, [] { return SolverSettings{}.search.xtol_rel; },
     always},
    {"solver", "rtol", Rule::kOdeRtol, [] { return ModelSpec{}.rtol; },
     [](const Shape& s) { return !s.paper || s.thrust_curve; }},
    {"solver", "atol_m", Rule::kOdeAtol, [] { return ModelSpec{}.atol; },
     [](const Shape& s) { return !s.paper || s.thrust_curve; }},
};

// String leaves: model names (README "Beyond constant air"); the first choice is the default.
struct TextLeafDef {
  const char* section;
  const char* key;
  std::vector<std::string> choices;
  std::string path() const { return fmt::format("{}.{}", section, key); }
};
const TextLeafDef kAtmosphereModel{"atmosphere", "model", {"constant", "exponential", "us1976"}};
const TextLeafDef kGravityModel{"gravity", "model", {"constant", "inverse_square"}};
// How the optimal program is found (README "The optimal program"): the necessary conditions,
// the direct method, or both (the direct one as a check).
const TextLeafDef kOptimalMethod{"solver", "optimal_method", {"indirect", "direct", "both"}};
const TextLeafDef* const kTextLeaves[] = {&kAtmosphereModel, &kGravityModel, &kOptimalMethod};
// File leaves: a path, relative to the spec file's folder (README "Real motors").
const TextLeafDef kThrustCurve{"engine", "thrust_curve", {}};
const TextLeafDef* const kFileLeaves[] = {&kThrustCurve};

const char* const kSections[] = {"vehicle", "engine", "atmosphere", "gravity", "solver"};
// Top-level keys that are not numeric leaves.
const char* const kTopLevelText[] = {"description"};

std::string path_of(const LeafDef& d) {
  return *d.section ? fmt::format("{}.{}", d.section, d.key) : std::string(d.key);
}

bool is_section(const std::string& name) {
  return std::find(std::begin(kSections), std::end(kSections), name) != std::end(kSections);
}

// A numeric or string leaf of the schema ("" section: a top-level key).
bool is_leaf(const std::string& section, const std::string& key) {
  const bool numeric = std::any_of(std::begin(kLeaves), std::end(kLeaves), [&](const LeafDef& d) {
    return section == d.section && key == d.key;
  });
  auto named = [&](const TextLeafDef* d) { return section == d->section && key == d->key; };
  return numeric || std::any_of(std::begin(kTextLeaves), std::end(kTextLeaves), named) ||
         std::any_of(std::begin(kFileLeaves), std::end(kFileLeaves), named);
}

std::string joined(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names)
    list += (list.empty() ? "" : ", ") + n;
  return list;
}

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
  }
  return "";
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
  }
  return false;
}

std::string type_name(const ordered_json& v) {
  if (v.is_number())
    return "a number";
  if (v.is_string())
    return "a string";
  if (v.is_boolean())
    return "a boolean";
  if (v.is_null())
    return "null";
  if (v.is_array())
    return "a list";
  return "an object";
}

}  // namespace

// ---- leaf values: a number, a list or a range -------------------------------------------------
namespace {

double finite_number(const ordered_json& v, const std::string& source, const std::string& pointer) {
  if (!v.is_number()) {
    throw SpecError(source, pointer, show(v),
                    fmt::format("expected a number, got {}", type_name(v)));
  }
  const double x = v.get<double>();
  if (!std::isfinite(x)) {
    throw SpecError(source, pointer, show(v), "must be a finite number");
  }
  return x;
}

std::vector<double> list_values(const ordered_json& v, const std::string& source,
                                const std::string& pointer) {
  if (v.empty()) {
    throw SpecError(source, pointer, "[]", "a list of values must not be empty");
  }
  if (v.size() > kMaxValuesPerLeaf) {
    throw SpecError(source, pointer, fmt::format("a list of {} values", v.size()),
                    fmt::format("a leaf may have at most {} values", kMaxValuesPerLeaf));
  }
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.push_back(finite_number(v[i], source, fmt::format("{}/{}", pointer, i)));
  }
  return out;
}

// Rejects keys of `object` other than `valid`, suggesting the closest ("in a range", ...).
void check_object_keys(const ordered_json& object, const std::vector<std::string>& valid,
                       const std::string& what, const std::string& source,
                       const std::string& pointer) {
  for (const auto& [k, _] : object.items()) {
    if (std::find(valid.begin(), valid.end(), k) != valid.end())
      continue;
    const std::string near = closest_name(k, valid);
    throw SpecError(source, pointer + "/" + escape_token(k), "",
                    near.empty() ? fmt::format("unknown key {} (valid: {})", what, joined(valid))
                                 : fmt::format("unknown key {}; did you mean \"{}\"?", what, near));
  }
}

std::vector<double> range_values(const ordered_json& v, const std::string& source,
                                 const std::string& pointer) {
  check_object_keys(v, {"from", "to", "step"}, "in a range", source, pointer);
  for (const char* k : {"from", "to", "step"}) {
    if (!v.contains(k)) {
      throw SpecError(
          source, pointer, show(v),
          fmt::format("a range needs \"from\", \"to\" and \"step\"; \"{}\" is missing", k));
    }
  }
  const double from = finite_number(v["from"], source, pointer + "/from");
  const double to = finite_number(v["to"], source, pointer + "/to");
  const double step = finite_number(v["step"], source, pointer + "/step");
  if (const auto problem = range_problem(from, to, step)) {
    switch (*problem) {
      case RangeProblem::kStepNotPositive:
        throw SpecError(source, pointer + "/step", show(v["step"]), "a range step must be > 0");
      case RangeProblem::kToBelowFrom:
        throw SpecError(source, pointer + "/to", show(v["to"]), "a range needs to >= from");
      case RangeProblem::kTooManyValues:
        throw SpecError(source, pointer, show(v),
                        fmt::format("the range has {:.4g} values; a leaf may have at most {}",
                                    std::floor((to - from) / step) + 1, kMaxValuesPerLeaf));
    }
  }
  return expand_range(from, to, step);
}

// The values of a numeric leaf: a number, a non-empty list of numbers, or a range object.
std::vector<double> leaf_values(const ordered_json& v, const std::string& source,
                                const std::string& pointer) {
  if (v.is_array())
    return list_values(v, source, pointer);
  if (v.is_object())
    return range_values(v, source, pointer);
  return {finite_number(v, source, pointer)};
}

// ---- --set PATH=VALUE -------------------------------------------------------------------------

ordered_json override_number(const std::string& s, const std::string& source,
                             const std::string& pointer) {
  try {
    std::size_t used = 0;
    const double x = std::stod(s, &used);
    if (used == s.size()) {
      return ordered_json(x);
    }
  } catch (const std::exception&) {
  }
  throw SpecError(source, pointer, fmt::format("\"{}\"", s), "expected a number");
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  std::string part;
  while (std::getline(in, part, sep)) {
    parts.push_back(part);
  }
  if (!s.empty() && s.back() == sep) {
    parts.emplace_back();
  }
  return parts;
}

// A --set value: "a:b:c" is a range, "a,b,c" a list, anything else JSON (or a bare string).
ordered_json override_value(const std::string& text, const std::string& source,
                            const std::string& pointer) {
  if (!text.empty() && (text.front() == '[' || text.front() == '{' || text.front() == '"')) {
    // The rules of a file's JSON: no duplicate keys, no NUL, finite numbers.
    try {
      return parse_json_strict(text, source);
    } catch (const SpecError& e) {
      throw SpecError(source, pointer + e.pointer(), text, e.rule());
    }
  }
  if (text.find(':') != std::string::npos) {
    const auto parts = split(text, ':');
    if (parts.size() != 3) {
      throw SpecError(source, pointer, fmt::format("\"{}\"", text),
                      "a range is written FROM:TO:STEP");
    }
    return ordered_json{{"from", override_number(parts[0], source, pointer)},
                        {"to", override_number(parts[1], source, pointer)},
                        {"step", override_number(parts[2], source, pointer)}};
  }
  if (text.find(',') != std::string::npos) {
    ordered_json list = ordered_json::array();
    for (const auto& p : split(text, ','))
      list.push_back(override_number(p, source, pointer));
    return list;
  }
  try {
    return ordered_json::parse(text);
  } catch (const ordered_json::parse_error&) {
    return ordered_json(text);
  } catch (const ordered_json::out_of_range&) {
    throw SpecError(source, pointer, fmt::format("\"{}\"", text), "must be a finite number");
  }
}

// Keys an earlier version read: the rule says what replaced them, not a near miss.
std::optional<std::string> retired_key_rule(const std::string& path) {
  if (path == "solver.simpson_panels") {
    return std::string(
        "no longer a setting: h_r and the Eq. 20b integrals use 20-node Gauss-Legendre "
        "quadrature, exact to round-off (docs/derivation.md §3.5); remove the key");
  }
  return std::nullopt;
}

// One --set PATH=VALUE, split and its path checked against the schema.
struct Assignment {
  std::string where;  // "--set PATH=VALUE", the source its errors name
  std::string path, pointer, section, key, value;
};

// A path the schema does not know: the closest path it knows (its leaves and `more`).
[[noreturn]] void throw_unknown_path(const Assignment& a, const std::vector<std::string>& more) {
  if (auto retired = retired_key_rule(a.path))
    throw SpecError(a.where, a.pointer, "", *retired);
  std::vector<std::string> all;
  for (const auto& d : kLeaves)
    all.push_back(path_of(d));
  for (const auto* d : kTextLeaves)
    all.push_back(fmt::format("{}.{}", d->section, d->key));
  for (const auto* d : kFileLeaves)
    all.push_back(fmt::format("{}.{}", d->section, d->key));
  if (a.section.empty())
    all.insert(all.end(), more.begin(), more.end());  // after the leaves: they win ties
  const std::string near = closest_name(a.path, all);
  throw SpecError(
      a.where, a.pointer, "",
      fmt::format("{}{}",
                  a.section.empty() || is_section(a.section) ? "unknown key" : "unknown section",
                  near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near)));
}

Assignment parse_assignment(const std::string& assignment) {
  Assignment a;
  a.where = fmt::format("--set {}", assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw SpecError(a.where, "", "",
                    "an override is written PATH=VALUE, e.g. vehicle.mass_ratio=6");
  }
  a.path = assignment.substr(0, eq);
  a.pointer = pointer_of(a.path);
  const auto dot = a.path.find('.');
  a.section = dot == std::string::npos ? "" : a.path.substr(0, dot);
  a.key = dot == std::string::npos ? a.path : a.path.substr(dot + 1);
  a.value = assignment.substr(eq + 1);
  if (!is_leaf(a.section, a.key)) {
    throw_unknown_path(a, {});
  }
  return a;
}

// --unset PATH: a leaf, a section or a top-level text key ("description").
Assignment parse_removal(const std::string& path) {
  Assignment a;
  a.where = quoted_text(fmt::format("--unset {}", path));
  a.path = path;
  a.pointer = pointer_of(path);
  const auto dot = path.find('.');
  a.section = dot == std::string::npos ? "" : path.substr(0, dot);
  a.key = dot == std::string::npos ? path : path.substr(dot + 1);
  const bool top_level =
      a.section.empty() &&
      (is_section(a.key) || std::find(std::begin(kTopLevelText), std::end(kTopLevelText), a.key) !=
                                std::end(kTopLevelText));
  if (!top_level && !is_leaf(a.section, a.key)) {
    std::vector<std::string> more(std::begin(kSections), std::end(kSections));
    more.insert(more.end(), std::begin(kTopLevelText), std::end(kTopLevelText));
    throw_unknown_path(a, more);
  }
  return a;
}

// Removes the key `a` names from `doc` (--unset PATH, --set PATH=null). @throw SpecError from
// a.where when the document does not hold it, suggesting the closest key it holds.
void remove_key(ordered_json& doc, const Assignment& a) {
  ordered_json* parent = &doc;
  if (!a.section.empty()) {
    const auto it = doc.find(a.section);
    parent = it != doc.end() && it->is_object() ? &*it : nullptr;
  }
  if (parent != nullptr && parent->erase(a.key) > 0) {
    return;
  }
  // The keys held where the key was looked for (the top level, or its section).
  std::vector<std::string> present;
  if (parent != nullptr) {
    for (const auto& [key, _] : parent->items())
      present.push_back(a.section.empty() ? key : fmt::format("{}.{}", a.section, key));
  }
  const std::string near = closest_name(a.path, present);
  const std::string hint = !near.empty() ? fmt::format("; did you mean \"{}\"?", near)
                           : present.empty()
                               ? ""
                               : quoted_text(fmt::format(" (it has {})", joined(present)));
  throw SpecError(a.where, a.pointer, "",
                  fmt::format("the spec has no such key, nothing to remove{}", hint));
}

// Applies the --unset removals to `doc`, in order.
void apply_removals(ordered_json& doc, const std::vector<std::string>& removals) {
  for (const std::string& path : removals) {
    remove_key(doc, parse_removal(path));
  }
}

// Writes the overrides into `doc`; returns which --set gave each pointer, in order.
std::vector<std::pair<std::string, std::string>> apply_overrides(
    ordered_json& doc, const std::string& source, const std::vector<std::string>& overrides) {
  std::vector<std::pair<std::string, std::string>> set_sources;
  for (const std::string& assignment : overrides) {
    const Assignment a = parse_assignment(assignment);
    ordered_json value = override_value(a.value, a.where, a.pointer);
    if (value.is_null()) {  // PATH=null removes the key, as --unset PATH does
      remove_key(doc, a);
      continue;
    }
    if (a.section.empty()) {
      doc[a.key] = std::move(value);
    } else {
      if (doc.contains(a.section) && !doc[a.section].is_object()) {
        throw SpecError(source, "/" + a.section, show(doc[a.section]),
                        "a section must be an object");
      }
      doc[a.section][a.key] = std::move(value);
    }
    set_sources.emplace_back(a.pointer, a.where);
  }
  return set_sources;
}

}  // namespace

// ---- the document and its shape ---------------------------------------------------------------

namespace spec_reader {

const ordered_json* Reader::find(const std::string& path) const {
  const auto dot = path.find('.');
  const std::string first = path.substr(0, dot);
  const auto it = doc.find(first);
  if (it == doc.end())
    return nullptr;
  if (dot == std::string::npos)
    return &*it;
  const auto leaf = it->find(path.substr(dot + 1));  // end() unless *it is an object
  return leaf == it->end() ? nullptr : &*leaf;
}

std::string Reader::source_of(const std::string& pointer) const {
  // The last --set of a pointer wins, so search from the end.
  // NOLINTNEXTLINE(modernize-loop-convert)
  for (auto it = set_sources.rbegin(); it != set_sources.rend(); ++it) {
    if (it->first == pointer)
      return it->second;
  }
  return source;
}

std::string Reader::blame(const std::vector<std::string>& pointers) const {
  for (const auto& p : pointers) {
    std::string s = source_of(p);
    if (s != source)
      return s;
  }
  return source;
}

}  // namespace spec_reader

namespace {

std::vector<std::string> section_keys(const std::string& section) {
  std::vector<std::string> keys;
  for (const auto& d : kLeaves) {
    if (section == d.section)
      keys.emplace_back(d.key);
  }
  for (const auto* d : kTextLeaves) {
    if (section == d->section)
      keys.emplace_back(d->key);
  }
  for (const auto* d : kFileLeaves) {
    if (section == d->section)
      keys.emplace_back(d->key);
  }
  if (section.empty()) {
    keys.insert(keys.end(), std::begin(kSections), std::end(kSections));
    keys.insert(keys.end(), std::begin(kTopLevelText), std::end(kTopLevelText));
  }
  return keys;
}

std::string unknown_key_rule(const std::string& key, const std::string& section) {
  if (auto retired = retired_key_rule(section.empty() ? key : section + "." + key))
    return *retired;
  const auto keys = section_keys(section);
  const std::string near = closest_name(key, keys);
  if (!near.empty())
    return fmt::format("unknown key; did you mean \"{}\"?", near);
  return fmt::format("unknown key (valid keys{}: {})", section.empty() ? "" : " of " + section,
                     joined(keys));
}

void check_section(const Reader& r, const std::string& key, const ordered_json& value) {
  if (!value.is_object()) {
    throw SpecError(
        r.source, "/" + key, show(value),
        fmt::format(
            "a section must be an object, got {}{}", type_name(value),
            key == "gravity" && value.is_number() ? "; did you mean \"gravity_m_s2\"?" : ""));
  }
  for (const auto& [k, _] : value.items()) {
    if (!is_leaf(key, k)) {
      const std::string at = fmt::format("/{}/{}", key, escape_token(k));
      throw SpecError(r.source_of(at), at, "", unknown_key_rule(k, key));
    }
  }
}

// Structure: a JSON object of known sections and keys only, each section an object.
// The "dispersion" section (README "Dispersion and sizing"): numeric leaves by dotted path, each
// with a distribution in --vary's form. @throw SpecError naming the member at fault.
void check_dispersion_section(const Reader& r, const ordered_json& value) {
  if (!value.is_object()) {
    throw SpecError(r.source, "/dispersion", show(value),
                    "expected an object of \"PATH\": \"DISTRIBUTION\" members");
  }
  for (const auto& member : value.items()) {
    const std::string& path = member.key();
    const ordered_json& dist = member.value();
    const std::string at = "/dispersion/" + escape_token(path);
    const auto dot = path.find('.');
    const bool numeric = std::any_of(std::begin(kLeaves), std::end(kLeaves),
                                     [&](const LeafDef& d) { return path_of(d) == path; });
    if (!numeric || dot == std::string::npos) {
      throw SpecError(r.source, at, "",
                      "a dispersion member names a numeric leaf by its dotted path, e.g. "
                      "vehicle.drag_coefficient");
    }
    if (!dist.is_string()) {
      throw SpecError(r.source, at, show(dist),
                      "expected a distribution (a string: normal:MEAN:SD, uniform:LO:HI or "
                      "triangular:LO:MODE:HI)");
    }
    try {
      parse_distribution(dist.get<std::string>());
    } catch (const UsageError& e) {
      throw SpecError(r.source, at, show(dist), e.what());
    }
  }
}

void check_structure(const Reader& r) {
  for (const auto& [key, value] : r.doc.items()) {
    if (key == "dispersion") {
      check_dispersion_section(r, value);
      continue;
    }
    const bool section = is_section(key);
    const bool text = std::find(std::begin(kTopLevelText), std::end(kTopLevelText), key) !=
                      std::end(kTopLevelText);
    if (!section && !text && !is_leaf("", key)) {
      throw SpecError(r.source, "/" + escape_token(key), "", unknown_key_rule(key, ""));
    }
    if (text && !value.is_string()) {
      throw SpecError(r.source, "/" + key, show(value), "expected a string");
    }
    if (section)
      check_section(r, key, value);
  }
}

std::string model_name(const Reader& r, const TextLeafDef& d) {
  const std::string path = fmt::format("{}.{}", d.section, d.key);
  const ordered_json* v = r.find(path);
  if (v == nullptr)
    return d.choices.front();
  const std::string at = pointer_of(path);
  if (!v->is_string()) {
    throw SpecError(r.source_of(at), at, show(*v),
                    fmt::format("expected a model name (a string), got {}", type_name(*v)));
  }
  std::string name = v->get<std::string>();
  if (std::find(d.choices.begin(), d.choices.end(), name) == d.choices.end()) {
    const std::string near = closest_name(name, d.choices);
    throw SpecError(r.source_of(at), at, show(*v),
                    fmt::format("unknown {} {}{} (valid: {})", d.section,
                                d.key == std::string("model") ? "model" : d.key,
                                near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near),
                                joined(d.choices)));
  }
  return name;
}

// engine.thrust_curve: a string naming a .eng or .csv file; its format ("eng" or "csv").
std::string motor_format(const Reader& r) {
  const std::string at = pointer_of(kThrustCurve.path());
  const ordered_json& v = *r.find(kThrustCurve.path());
  if (!v.is_string() || v.get<std::string>().empty()) {
    throw SpecError(r.source_of(at), at, show(v),
                    fmt::format("expected the path of a motor file (a non-empty string), got {}",
                                type_name(v)));
  }
  auto format = motor_file_format(v.get<std::string>());
  if (!format) {
    throw SpecError(r.source_of(at), at, show(v),
                    "a motor file is a RASP .eng file or a .csv of time_s,thrust_N (named by its "
                    "extension)");
  }
  return *format;
}

Shape read_shape(const Reader& r) {
  Shape s;
  s.atmosphere_model = model_name(r, kAtmosphereModel);
  s.gravity_model = model_name(r, kGravityModel);
  s.optimal_method = model_name(r, kOptimalMethod);
  s.optimal_method_given = r.present("solver.optimal_method");
  s.us1976 = s.atmosphere_model == "us1976";
  s.exponential = s.atmosphere_model == "exponential";
  s.gravity_section = r.present("gravity");
  s.inverse_square = s.gravity_model == "inverse_square";
  const ordered_json* cd = r.find("vehicle.drag_coefficient");
  s.cd_table = cd != nullptr && cd->is_object() && (cd->contains("mach") || cd->contains("cd"));
  s.thrust_curve = r.present("engine.thrust_curve");
  s.isp = r.present("engine.isp_s");
  s.direct_jet = r.present("engine.jet_velocity_m_s") || s.isp || s.thrust_curve;
  s.has_molar_mass = r.present("engine.molar_mass_kg_kmol");
  if (s.thrust_curve)
    s.eng_motor = motor_format(r) == "eng";
  s.has_density = r.present("atmosphere.density_kg_m3");
  s.has_temperature = r.present("atmosphere.temperature_K");
  const bool has_exit_pressure =
      r.present("engine.exit_pressure_atm") || r.present("engine.exit_pressure_Pa");
  s.paper = !s.us1976 && !s.exponential && !s.inverse_square && !has_exit_pressure && !s.cd_table;
  return s;
}

}  // namespace

// ---- leaves and defaults ----------------------------------------------------------------------
namespace {

// vehicle.drag_coefficient as a Cd(Mach) table, into models.cd_mach and models.cd_table.
void read_cd_table(const Reader& r, ModelSpec& models) {
  const std::string pointer = "/vehicle/drag_coefficient";
  const ordered_json& t = *r.find("vehicle.drag_coefficient");
  const std::string src = r.source_of(pointer);
  check_object_keys(t, {"mach", "cd"}, "in a Cd table", src, pointer);
  for (const char* k : {"mach", "cd"}) {
    if (!t.contains(k) || !t[k].is_array()) {
      throw SpecError(src, pointer + (t.contains(k) ? std::string("/") + k : ""),
                      t.contains(k) ? show(t[k]) : show(t),
                      fmt::format("a Cd table is {{\"mach\": [...], \"cd\": [...]}}; \"{}\" "
                                  "must be a list of numbers",
                                  k));
    }
    auto& out = std::string(k) == "mach" ? models.cd_mach : models.cd_table;
    for (std::size_t i = 0; i < t[k].size(); ++i) {
      out.push_back(finite_number(t[k][i], src, fmt::format("{}/{}/{}", pointer, k, i)));
    }
  }
  std::size_t bad = 0;
  bool in_mach = true;
  if (auto problem = mach_table_problem(models.cd_mach, models.cd_table, &bad, &in_mach)) {
    const auto& list = in_mach ? models.cd_mach : models.cd_table;
    const bool lengths = models.cd_mach.size() != models.cd_table.size();
    const bool row = !lengths && models.cd_mach.size() >= 2;
    throw SpecError(src,
                    row ? fmt::format("{}/{}/{}", pointer, in_mach ? "mach" : "cd", bad) : pointer,
                    row ? fmt::format("{}", list[bad]) : "", *problem);
  }
}

// The path of engine.thrust_curve as opened: relative to the spec file's folder when the file
// gives it, to the current directory when a --set, standard input or the embedded spec does.
std::string motor_path(const Reader& r) {
  std::string path = r.find(kThrustCurve.path())->get<std::string>();
  const bool from_file = r.source_of(pointer_of(kThrustCurve.path())) == r.source &&
                         r.source != kStandardInputName && r.source != kEmbeddedSpecName;
  if (!from_file || std::filesystem::path(path).is_absolute())
    return path;
  return (std::filesystem::path(r.source).parent_path() / path).lexically_normal().string();
}

// Reads the motor file of engine.thrust_curve into `models`; a .eng file's masses become the
// leaves engine.propellant_mass_kg and engine.motor_mass_kg, their source the file.
void read_motor(const Reader& r, ModelSpec& models, std::vector<Spec::Leaf>& leaves) {
  const std::string at = pointer_of(kThrustCurve.path());
  const std::string path = motor_path(r);
  std::string text;
  try {
    text = read_input_file(path, "a motor file", kMaxMotorFileBytes);
  } catch (const SpecError& e) {
    throw SpecError(r.source_of(at), at, show(*r.find(kThrustCurve.path())),
                    fmt::format("the motor file {}: {}", e.source(), e.rule()));
  }
  const std::string shown = quoted_text(path);
  MotorFile m = parse_motor_file(text, *motor_file_format(path), shown);
  models.thrust_curve = std::make_shared<const ThrustCurve>(std::move(m.curve));
  models.motor_name = m.name;
  models.motor_file = shown;
  if (m.is_eng()) {
    leaves.push_back({"engine.propellant_mass_kg",
                      "/engine/propellant_mass_kg",
                      shown,
                      {*m.propellant_mass_kg},
                      {}});
    leaves.push_back(
        {"engine.motor_mass_kg", "/engine/motor_mass_kg", shown, {*m.total_mass_kg}, {}});
  }
}

// A leaf given in the spec (its values checked against its rule), or defaulted, or absent.
std::optional<Spec::Leaf> read_leaf(const Reader& r, const Shape& shape, const LeafDef& d) {
  const std::string path = path_of(d);
  Spec::Leaf leaf{path, pointer_of(path), "default", {}, {}};
  const ordered_json* v = r.find(path);
  if (v == nullptr) {
    if (d.default_value == nullptr || !d.defaulted(shape))
      return std::nullopt;
    leaf.values = {d.default_value()};
    return leaf;
  }
  leaf.source = r.source_of(leaf.pointer);
  leaf.values = leaf_values(*v, leaf.source, leaf.pointer);
  for (std::size_t i = 0; i < leaf.values.size(); ++i) {
    if (!satisfies(d.rule, leaf.values[i])) {
      throw SpecError(
          leaf.source, v->is_array() ? fmt::format("{}/{}", leaf.pointer, i) : leaf.pointer,
          fmt::format("{}", leaf.values[i]), fmt::format("{} {}", d.key, rule_text(d.rule)));
    }
  }
  return leaf;
}

// The notes on what was assumed: air's gas properties for an exhaust given by its chamber state
// without its own.
std::vector<std::string> reader_notes(const Reader& r, const Shape& shape) {
  const bool gamma = r.present("engine.gamma");
  const bool gas = r.present("engine.gas_constant_J_kgK") || shape.has_molar_mass;
  if (shape.direct_jet || (gamma && gas))
    return {};
  return {
      fmt::format("the exhaust gas was assumed to be air ({}): give engine.gamma and "
                  "engine.molar_mass_kg_kmol (or gas_constant_J_kgK) of the propellant's products, "
                  "typically gamma 1.2 and 22-26 kg/kmol",
                  !gamma && !gas ? fmt::format("gamma {}, R {} J/(kg K)", PaperDefaults{}.gamma,
                                               PaperDefaults{}.jet_gas_constant_J_kgK)
                  : !gamma       ? fmt::format("gamma {}", PaperDefaults{}.gamma)
                           : fmt::format("R {} J/(kg K)", PaperDefaults{}.jet_gas_constant_J_kgK))};
}

// The resolved document: every leaf with its values, defaults included.
ordered_json resolved_document(const std::vector<Spec::Leaf>& leaves, const Reader& r,
                               const Shape& shape, const ModelSpec& models) {
  ordered_json resolved = ordered_json::object();
  for (const auto& leaf : leaves) {
    ordered_json v =
        leaf.values.size() == 1 ? ordered_json(leaf.values[0]) : ordered_json(leaf.values);
    const auto dot = leaf.path.find('.');
    if (dot == std::string::npos) {
      resolved[leaf.path] = std::move(v);
    } else {
      resolved[leaf.path.substr(0, dot)][leaf.path.substr(dot + 1)] = std::move(v);
    }
  }
  // Model names and the Cd table, only when given or not the paper's (the paper spec's
  // resolved document is unchanged).
  if (r.present("atmosphere.model") || shape.atmosphere_model != "constant") {
    resolved["atmosphere"]["model"] = shape.atmosphere_model;
  }
  if (shape.gravity_section) {
    resolved["gravity"]["model"] = shape.gravity_model;
  }
  if (shape.optimal_method_given || !shape.paper) {
    resolved["solver"]["optimal_method"] = shape.optimal_method;
  }
  if (shape.cd_table) {
    resolved["vehicle"]["drag_coefficient"] = {{"mach", models.cd_mach}, {"cd", models.cd_table}};
  }
  if (shape.thrust_curve) {
    resolved["engine"]["thrust_curve"] = *r.find(kThrustCurve.path());
  }
  return resolved;
}

}  // namespace

std::optional<double> spec_default(const std::string& path) {
  for (const auto& d : kLeaves) {
    if (path == path_of(d) && d.default_value != nullptr)
      return d.default_value();
  }
  return std::nullopt;
}

// ---- Spec -------------------------------------------------------------------------------------

Spec Spec::from_file(const std::string& path, const std::vector<std::string>& overrides,
                     const std::vector<std::string>& removals) {
  if (path == "-") {
    return from_text(read_standard_input("a spec", kMaxSpecFileBytes), kStandardInputName,
                     overrides, removals);
  }
  return from_text(read_input_file(path, "a spec file", kMaxSpecFileBytes), path, overrides,
                   removals);
}

Spec Spec::from_text(const std::string& text, const std::string& source,
                     const std::vector<std::string>& overrides,
                     const std::vector<std::string>& removals) {
  return build(parse_json_strict(text, source), source, overrides, removals);
}

const char* Spec::paper_default_text() {
  return R"({
  "description": "Lee (2012), section 3.3: the paper's case",
  "vehicle": { "dry_mass_kg": 200, "mass_ratio": [4, 6, 8], "diameter_m": 0.3, "drag_coefficient": 0.9 },
  "engine": { "chamber_temperature_K": 2500, "chamber_pressure_atm": 100,
              "gamma": 1.4, "gas_constant_J_kgK": 287.05 },
  "atmosphere": { "temperature_K": 300, "pressure_atm": 1, "gas_constant_J_kgK": 287.05 },
  "gravity_m_s2": 9.80665,
  "solver": { "intervals": 100 }
}
)";
}

Spec Spec::paper_default(const std::vector<std::string>& overrides,
                         const std::vector<std::string>& removals) {
  return from_text(paper_default_text(), kEmbeddedSpecName, overrides, removals);
}

// The reader in its steps: --unset, --set, structure, shape (models), cross-field rules, leaves and
// defaults, the resolved document, the rules between values.
Spec Spec::build(ordered_json doc, const std::string& source,
                 const std::vector<std::string>& overrides,
                 const std::vector<std::string>& removals) {
  if (!doc.is_object()) {
    throw SpecError(source, "", show(doc),
                    fmt::format("a spec is a JSON object, got {}", type_name(doc)));
  }
  apply_removals(doc, removals);
  auto set_sources = apply_overrides(doc, source, overrides);
  const Reader r{std::move(doc), source, std::move(set_sources)};
  check_structure(r);
  const Shape shape = read_shape(r);
  spec_reader::check_cross_rules(r, shape);

  Spec spec;
  spec.source_ = source;
  for (const auto& d : kLeaves) {
    if (shape.cd_table && path_of(d) == "vehicle.drag_coefficient") {
      read_cd_table(r, spec.models_);
    } else if (auto leaf = read_leaf(r, shape, d)) {
      if (leaf->values.size() > 1)
        spec.swept_.push_back(spec.leaves_.size());
      spec.leaves_.push_back(std::move(*leaf));
    }
  }
  if (shape.thrust_curve)
    read_motor(r, spec.models_, spec.leaves_);
  spec.models_.atmosphere = shape.us1976        ? AtmosphereModel::kUs1976
                            : shape.exponential ? AtmosphereModel::kExponential
                                                : AtmosphereModel::kConstant;
  spec.models_.gravity =
      shape.inverse_square ? GravityModel::kInverseSquare : GravityModel::kConstant;
  spec.models_.optimal_method = shape.optimal_method == "direct" ? OptimalMethod::kDirect
                                : shape.optimal_method == "both" ? OptimalMethod::kBoth
                                                                 : OptimalMethod::kIndirect;
  spec.resolved_ = resolved_document(spec.leaves_, r, shape, spec.models_);
  if (const ordered_json* d = r.find("dispersion")) {
    for (const auto& [path, dist] : d->items())
      spec.dispersion_.emplace_back(path, dist.get<std::string>());
    spec.resolved_["dispersion"] = *d;
  }
  spec.notes_ = reader_notes(r, shape);
  spec.check_cases();
  return spec;
}

const Spec::Leaf* Spec::find(const std::string& path) const {
  for (const auto& leaf : leaves_) {
    if (leaf.path == path)
      return &leaf;
  }
  return nullptr;
}

std::size_t Spec::case_count() const {
  std::size_t n = 1;
  for (std::size_t i : swept_) {
    const std::size_t k = leaves_[i].values.size();
    if (n > std::numeric_limits<std::size_t>::max() / k) {
      return std::numeric_limits<std::size_t>::max();
    }
    n *= k;
  }
  return n;
}

std::vector<std::string> Spec::swept_paths() const {
  std::vector<std::string> paths;
  for (std::size_t i : swept_)
    paths.push_back(leaves_[i].path);
  return paths;
}

void Spec::check_cases() const {
  spec_reader::check_case_rules(leaves_, models_);
}

// ---- one case ---------------------------------------------------------------------------------
namespace {

// The values of one case: each leaf's value at its pick.
struct CaseValues {
  const std::vector<Spec::Leaf>& leaves;
  const std::vector<std::size_t>& pick;

  std::optional<double> get(std::string_view path) const {
    for (std::size_t i = 0; i < leaves.size(); ++i) {
      if (std::string_view(leaves[i].path) == path)  // lengths first: a sweep reads every case
        return leaves[i].values[pick[i]];
    }
    return std::nullopt;
  }
};

std::optional<double> in_pascal(std::optional<double> atm, std::optional<double> pa) {
  if (atm)
    return *atm * units::kPascalPerAtmosphere;
  return pa;
}

void read_vehicle(const CaseValues& v, CaseSpec& s) {
  s.dry_mass_kg = *v.get("vehicle.dry_mass_kg");
  if (const auto& curve = s.models.thrust_curve) {
    // The rocket without its motor, plus the motor: loaded at launch, empty at burnout.
    s.motor = Motor{s.models.motor_name, *curve, *v.get("engine.propellant_mass_kg"),
                    *v.get("engine.motor_mass_kg")};
    s.launch_mass_kg = s.dry_mass_kg + s.motor->total_mass_kg;
    s.dry_mass_kg += s.motor->empty_mass_kg();
  } else if (auto r = v.get("vehicle.mass_ratio")) {
    s.launch_mass_kg = s.dry_mass_kg * *r;  // Eq. 29a
  } else {
    s.launch_mass_kg = s.dry_mass_kg + *v.get("vehicle.propellant_mass_kg");  // Eq. 29b
  }
  s.diameter_m = *v.get("vehicle.diameter_m");
  s.max_acceleration_g = v.get("vehicle.max_acceleration_g");
  s.max_dynamic_pressure_Pa = v.get("vehicle.max_dynamic_pressure_Pa");
  if (s.models.cd_mach.empty()) {
    s.drag_coefficient = *v.get("vehicle.drag_coefficient");
  } else {
    s.drag_coefficient = MachTableDragCoefficient(s.models.cd_mach, s.models.cd_table).at(0.0);
  }
}

// The model parameters present replace ModelSpec's defaults.
void read_model_parameters(const CaseValues& v, ModelSpec& m) {
  const std::pair<const char*, double*> parameters[] = {
      {"atmosphere.scale_height_m", &m.scale_height_m},
      {"atmosphere.launch_altitude_m", &m.launch_altitude_m},
      {"gravity.surface_m_s2", &m.surface_gravity_m_s2},
      {"gravity.radius_m", &m.planet_radius_m},
      {"solver.rtol", &m.rtol},
      {"solver.atol_m", &m.atol},
  };
  for (const auto& [path, member] : parameters) {
    if (auto x = v.get(path))
      *member = *x;
  }
  if (auto pe = in_pascal(v.get("engine.exit_pressure_atm"), v.get("engine.exit_pressure_Pa")))
    m.exit_pressure_Pa = *pe;
}

// The air at launch: the standard's at the launch site (from the model flown), or as given.
void read_air(const CaseValues& v, CaseSpec& s) {
  if (s.models.atmosphere == AtmosphereModel::kUs1976) {
    const AirState air = UsStandardAtmosphere1976(s.models.launch_altitude_m).at(0.0);
    s.air_pressure_Pa = air.pressure_Pa;
    s.air_temperature_K = air.temperature_K;
    s.air_density_kg_m3 = air.density_kg_m3;
    return;
  }
  s.air_pressure_Pa = in_pascal(v.get("atmosphere.pressure_atm"), v.get("atmosphere.pressure_Pa"));
  if (auto rho = v.get("atmosphere.density_kg_m3")) {
    s.air_density_kg_m3 = *rho;
  } else {
    s.air_temperature_K = *v.get("atmosphere.temperature_K");
    s.air_density_kg_m3 = ideal_gas_density(*s.air_pressure_Pa, *s.air_temperature_K,
                                            *v.get("atmosphere.gas_constant_J_kgK"));
  }
}

// The jet velocity at launch: given, the ideal expansion to the ambient pressure, or the
// effective exhaust velocity of the design-exit nozzle flown.
void read_engine(const CaseValues& v, CaseSpec& s) {
  s.max_thrust_to_weight = v.get("engine.max_thrust_to_weight");
  if (auto vj = v.get("engine.jet_velocity_m_s")) {
    s.jet_velocity_m_s = *vj;
    return;
  }
  if (auto isp = v.get("engine.isp_s")) {
    s.jet_velocity_m_s = *isp * units::kStandardGravity;  // c = Isp g0
    return;
  }
  if (s.motor) {
    s.jet_velocity_m_s = s.motor->exhaust_velocity_m_s();  // c = I / m_p
    return;
  }
  ChamberState ch{};
  ch.temperature_K = *v.get("engine.chamber_temperature_K");
  ch.pressure_Pa =
      *in_pascal(v.get("engine.chamber_pressure_atm"), v.get("engine.chamber_pressure_Pa"));
  ch.gamma = *v.get("engine.gamma");
  const auto molar_mass = v.get("engine.molar_mass_kg_kmol");
  ch.gas_constant_J_kgK =
      molar_mass ? units::kMolarGasConstant / *molar_mass : *v.get("engine.gas_constant_J_kgK");
  s.chamber = ch;
  if (ch.pressure_Pa > *s.air_pressure_Pa) {
    s.jet_velocity_m_s = ideal_jet_velocity(ch, *s.air_pressure_Pa);
  }
  const auto& p_e = s.models.exit_pressure_Pa;
  if (p_e && *p_e < ch.pressure_Pa) {
    s.jet_velocity_m_s = DesignExitNozzle(ch, *p_e).exhaust_velocity(*s.air_pressure_Pa);
  }
}

// g at launch: given, or the gravity model's at the launch site (from the model flown).
void read_gravity(const CaseValues& v, CaseSpec& s) {
  const ModelSpec& m = s.models;
  if (auto g = v.get("gravity_m_s2")) {
    s.gravity_m_s2 = *g;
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

void read_solver(const CaseValues& v, SolverSettings& solver) {
  solver.intervals = static_cast<int>(*v.get("solver.intervals"));
  solver.correction.phi_r = *v.get("solver.phi_r");
  solver.correction.c_a = *v.get("solver.c_a");
  solver.search.xtol_rel = *v.get("solver.xtol_rel");
}

}  // namespace

namespace {

// The CaseSpec of the leaves at their picks.
CaseSpec case_spec_of(const std::vector<Spec::Leaf>& leaves, const std::vector<std::size_t>& pick,
                      const ModelSpec& models) {
  const CaseValues values{leaves, pick};
  CaseSpec s;
  s.models = models;
  read_model_parameters(values, s.models);
  read_vehicle(values, s);
  read_air(values, s);
  read_engine(values, s);
  read_gravity(values, s);
  read_solver(values, s.solver);
  return s;
}

}  // namespace

Case Spec::at(std::size_t index) const {
  Case c;
  c.index = index;
  // Mixed-radix decoding, the last swept leaf varying fastest.
  std::vector<std::size_t> pick(leaves_.size(), 0);
  std::size_t rest = index;
  for (auto it = swept_.rbegin(); it != swept_.rend(); ++it) {  // NOLINT(modernize-loop-convert)
    const std::size_t k = leaves_[*it].values.size();
    pick[*it] = rest % k;
    rest /= k;
  }
  for (std::size_t i : swept_) {
    c.parameters.emplace_back(leaves_[i].path, leaves_[i].values[pick[i]]);
  }
  c.spec = case_spec_of(leaves_, pick, models_);
  return c;
}

Case Spec::sample(const CaseParameters& values, const std::string& origin) const {
  if (!swept_.empty()) {
    const std::string& path = leaves_[swept_.front()].path;
    throw UsageError(
        fmt::format("{}: needs one case, and the spec sweeps {} (pick one with --set {}=VALUE)",
                    origin, path, path));
  }
  std::vector<Leaf> leaves = leaves_;
  for (const auto& given : values) {
    const std::string& path = given.first;
    const double value = given.second;
    const auto leaf =
        std::find_if(leaves.begin(), leaves.end(), [&](const Leaf& l) { return l.path == path; });
    const auto* const def = std::find_if(std::begin(kLeaves), std::end(kLeaves),
                                         [&](const LeafDef& d) { return path_of(d) == path; });
    if (leaf == leaves.end() || def == std::end(kLeaves)) {
      throw UsageError(fmt::format(
          "{}: {} is no numeric leaf of this spec (give it a nominal value in the spec)", origin,
          path));
    }
    if (!satisfies(def->rule, value)) {
      throw SpecError(origin, leaf->pointer, fmt::format("{}", value),
                      fmt::format("{} {}", def->key, rule_text(def->rule)));
    }
    leaf->values = {value};
    leaf->source = origin;
  }
  spec_reader::check_case_rules(leaves, models_);
  Case c;
  c.parameters = values;
  c.spec = case_spec_of(leaves, std::vector<std::size_t>(leaves.size(), 0), models_);
  return c;
}

}  // namespace apogee

// The spec reader (spec.hpp) in its steps: a leaf's values, --unset and --set, the document's
// structure and shape, the leaves and defaults (the schema is spec_schema.cpp, the rules between
// keys and values spec_rules.cpp), and the sweep: the cases as the cartesian product of the swept
// leaves, each case's inputs handed to case_spec_from.

#include "apogee/io/spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "apogee/case/case_inputs.hpp"
#include "apogee/case/dispersion.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/input_file.hpp"
#include "apogee/io/motor_file.hpp"
#include "apogee/models/drag.hpp"
#include "spec_reader.hpp"

namespace apogee::spec_reader {

// ---- leaf values: a number, a list or a range -------------------------------------------------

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

namespace {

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

}  // namespace

std::vector<double> leaf_values(const ordered_json& v, const std::string& source,
                                const std::string& pointer) {
  if (v.is_array())
    return list_values(v, source, pointer);
  if (v.is_object())
    return range_values(v, source, pointer);
  return {finite_number(v, source, pointer)};
}

// ---- --set PATH=VALUE and --unset PATH -------------------------------------------------------

namespace {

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

// One --set PATH=VALUE, split and its path checked against the schema.
struct Assignment {
  std::string where;  // "--set PATH=VALUE", the source its errors name
  std::string path, pointer, section, key, value;
};

// A path the schema does not know: the closest path it knows (its leaves and `more`).
[[noreturn]] void throw_unknown_path(const Assignment& a, const std::vector<std::string>& more) {
  if (auto retired = retired_key_rule(a.path))
    throw SpecError(a.where, a.pointer, "", *retired);
  std::vector<std::string> all = leaf_paths();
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
  const bool top_level = a.section.empty() && (is_section(a.key) || is_top_level_text(a.key));
  if (!top_level && !is_leaf(a.section, a.key)) {
    throw_unknown_path(a, top_level_names());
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

}  // namespace

void apply_removals(ordered_json& doc, const std::vector<std::string>& removals) {
  for (const std::string& path : removals) {
    remove_key(doc, parse_removal(path));
  }
}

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

// ---- the document and its shape ---------------------------------------------------------------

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

namespace {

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
    if (numeric_leaf(path) == nullptr || path.find('.') == std::string::npos) {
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

std::string model_name(const Reader& r, TextLeaf leaf_name) {
  const LeafDef& d = leaf(leaf_name);
  const ordered_json* v = r.find(d);
  if (v == nullptr)
    return d.choices.front();
  const std::string at = d.pointer();
  if (!v->is_string()) {
    throw SpecError(r.source_of(at), at, show(*v),
                    fmt::format("expected a model name (a string), got {}", type_name(*v)));
  }
  std::string name = v->get<std::string>();
  const std::vector<std::string> choices(d.choices.begin(), d.choices.end());
  if (std::find(choices.begin(), choices.end(), name) == choices.end()) {
    const std::string near = closest_name(name, choices);
    throw SpecError(r.source_of(at), at, show(*v),
                    fmt::format("unknown {} {}{} (valid: {})", d.section,
                                d.key == std::string("model") ? "model" : d.key,
                                near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near),
                                joined(choices)));
  }
  return name;
}

// engine.thrust_curve: a string naming a .eng or .csv file; its format ("eng" or "csv").
std::string motor_format(const Reader& r) {
  const LeafDef& d = leaf(TextLeaf::kThrustCurve);
  const std::string at = d.pointer();
  const ordered_json& v = *r.find(d);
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

}  // namespace

void check_structure(const Reader& r) {
  for (const auto& [key, value] : r.doc.items()) {
    if (key == "dispersion") {
      check_dispersion_section(r, value);
      continue;
    }
    const bool section = is_section(key);
    const bool text = is_top_level_text(key);
    if (!section && !text && !is_leaf("", key)) {
      throw SpecError(r.source, fmt::format("/{}", escape_token(key)), "",
                      unknown_key_rule(key, ""));
    }
    if (text && !value.is_string()) {
      throw SpecError(r.source, "/" + key, show(value), "expected a string");
    }
    if (section)
      check_section(r, key, value);
  }
}

Shape read_shape(const Reader& r) {
  using In = CaseInputs;
  Shape s;
  s.atmosphere_model = model_name(r, TextLeaf::kAtmosphereModel);
  s.gravity_model = model_name(r, TextLeaf::kGravityModel);
  s.optimal_method = model_name(r, TextLeaf::kOptimalMethod);
  s.optimal_method_given = r.present(leaf(TextLeaf::kOptimalMethod));
  s.us1976 = s.atmosphere_model == "us1976";
  s.exponential = s.atmosphere_model == "exponential";
  s.gravity_section = r.present("gravity");
  s.inverse_square = s.gravity_model == "inverse_square";
  const ordered_json* cd = r.find(leaf(&In::drag_coefficient));
  s.cd_table = cd != nullptr && cd->is_object() && (cd->contains("mach") || cd->contains("cd"));
  s.thrust_curve = r.present(leaf(TextLeaf::kThrustCurve));
  s.isp = r.present(&In::isp_s);
  s.direct_jet = r.present(&In::jet_velocity_m_s) || s.isp || s.thrust_curve;
  s.has_molar_mass = r.present(&In::molar_mass_kg_kmol);
  if (s.thrust_curve)
    s.eng_motor = motor_format(r) == "eng";
  s.has_density = r.present(&In::air_density_kg_m3);
  s.has_temperature = r.present(&In::air_temperature_K);
  const bool has_exit_pressure =
      r.present(&In::exit_pressure_atm) || r.present(&In::exit_pressure_Pa);
  s.paper = !s.us1976 && !s.exponential && !s.inverse_square && !has_exit_pressure && !s.cd_table;
  return s;
}

// ---- leaves and defaults ----------------------------------------------------------------------

namespace {

Spec::Leaf leaf_of(const LeafDef& d, std::string source, std::vector<double> values) {
  return {d.path(), d.pointer(), std::move(source), std::move(values), d.input};
}

// The member of `doc` at the leaf's path, created when missing.
ordered_json& member_at(ordered_json& doc, const LeafDef& d) {
  return *d.section ? doc[d.section][d.key] : doc[d.key];
}

// The path of engine.thrust_curve as opened: relative to the spec file's folder when the file
// gives it, to the current directory when a --set, standard input or the embedded spec does.
std::string motor_path(const Reader& r) {
  const LeafDef& d = leaf(TextLeaf::kThrustCurve);
  std::string path = r.find(d)->get<std::string>();
  const bool from_file = r.source_of(d.pointer()) == r.source && r.source != kStandardInputName &&
                         r.source != kEmbeddedSpecName;
  if (!from_file || std::filesystem::path(path).is_absolute())
    return path;
  return (std::filesystem::path(r.source).parent_path() / path).lexically_normal().string();
}

}  // namespace

void read_cd_table(const Reader& r, ModelSpec& models) {
  const LeafDef& d = leaf(&CaseInputs::drag_coefficient);
  const std::string pointer = d.pointer();
  const ordered_json& t = *r.find(d);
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

void read_motor(const Reader& r, ModelSpec& models, std::vector<Spec::Leaf>& leaves) {
  const LeafDef& d = leaf(TextLeaf::kThrustCurve);
  const std::string at = d.pointer();
  const std::string path = motor_path(r);
  std::string text;
  try {
    text = read_input_file(path, "a motor file", kMaxMotorFileBytes);
  } catch (const SpecError& e) {
    throw SpecError(r.source_of(at), at, show(*r.find(d)),
                    fmt::format("the motor file {}: {}", e.source(), e.rule()));
  }
  const std::string shown = quoted_text(path);
  MotorFile m = parse_motor_file(text, *motor_file_format(path), shown);
  models.thrust_curve = std::make_shared<const ThrustCurve>(std::move(m.curve));
  models.motor_name = m.name;
  models.motor_file = shown;
  if (m.is_eng()) {
    leaves.push_back(
        leaf_of(leaf(&CaseInputs::motor_propellant_mass_kg), shown, {*m.propellant_mass_kg}));
    leaves.push_back(leaf_of(leaf(&CaseInputs::motor_mass_kg), shown, {*m.total_mass_kg}));
  }
}

std::optional<Spec::Leaf> read_leaf(const Reader& r, const Shape& shape, const LeafDef& d) {
  const ordered_json* v = r.find(d);
  if (v == nullptr) {
    if (d.default_value == nullptr || !d.defaulted(shape))
      return std::nullopt;
    return leaf_of(d, "default", {d.default_value()});
  }
  Spec::Leaf leaf = leaf_of(d, r.source_of(d.pointer()), {});
  leaf.values = leaf_values(*v, leaf.source, leaf.pointer);
  for (std::size_t i = 0; i < leaf.values.size(); ++i) {
    if (!satisfies(d.rule, leaf.values[i])) {
      throw SpecError(leaf.source,
                      v->is_array() ? fmt::format("{}/{}", leaf.pointer, i) : leaf.pointer,
                      fmt::format("{}", leaf.values[i]), d.rule_broken());
    }
  }
  return leaf;
}

// Air's gas properties for an exhaust given by its chamber state without its own.
std::vector<std::string> reader_notes(const Reader& r, const Shape& shape) {
  const bool gamma = r.present(&CaseInputs::gamma);
  const bool gas = r.present(&CaseInputs::jet_gas_constant_J_kgK) || shape.has_molar_mass;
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

ordered_json resolved_document(const std::vector<Spec::Leaf>& leaves, const Reader& r,
                               const Shape& shape, const ModelSpec& models) {
  ordered_json resolved = ordered_json::object();
  for (const auto& l : leaves) {
    member_at(resolved, leaf(l.input)) =
        l.values.size() == 1 ? ordered_json(l.values[0]) : ordered_json(l.values);
  }
  // Model names and the Cd table, only when given or not the paper's (the paper spec's
  // resolved document is unchanged).
  const LeafDef& atmosphere = leaf(TextLeaf::kAtmosphereModel);
  if (r.present(atmosphere) || shape.atmosphere_model != atmosphere.choices.front()) {
    member_at(resolved, atmosphere) = shape.atmosphere_model;
  }
  if (shape.gravity_section) {
    member_at(resolved, leaf(TextLeaf::kGravityModel)) = shape.gravity_model;
  }
  if (shape.optimal_method_given || !shape.paper) {
    member_at(resolved, leaf(TextLeaf::kOptimalMethod)) = shape.optimal_method;
  }
  if (shape.cd_table) {
    member_at(resolved, leaf(&CaseInputs::drag_coefficient)) = {{"mach", models.cd_mach},
                                                                {"cd", models.cd_table}};
  }
  if (shape.thrust_curve) {
    const LeafDef& curve = leaf(TextLeaf::kThrustCurve);
    member_at(resolved, curve) = *r.find(curve);
  }
  return resolved;
}

}  // namespace apogee::spec_reader

namespace apogee {

using nlohmann::ordered_json;
using spec_reader::LeafDef;
using spec_reader::Reader;
using spec_reader::Shape;
using spec_reader::show;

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
                    fmt::format("a spec is a JSON object, got {}", spec_reader::type_name(doc)));
  }
  spec_reader::apply_removals(doc, removals);
  auto set_sources = spec_reader::apply_overrides(doc, source, overrides);
  const Reader r{std::move(doc), source, std::move(set_sources)};
  spec_reader::check_structure(r);
  const Shape shape = spec_reader::read_shape(r);
  spec_reader::check_cross_rules(r, shape);

  Spec spec;
  spec.source_ = source;
  for (const LeafDef& d : spec_reader::schema_leaves()) {
    if (d.type != spec_reader::Type::kNumber)
      continue;
    if (shape.cd_table && d.input == &CaseInputs::drag_coefficient) {
      spec_reader::read_cd_table(r, spec.models_);
    } else if (auto leaf = spec_reader::read_leaf(r, shape, d)) {
      if (leaf->values.size() > 1)
        spec.swept_.push_back(spec.leaves_.size());
      spec.leaves_.push_back(std::move(*leaf));
    }
  }
  if (shape.thrust_curve)
    spec_reader::read_motor(r, spec.models_, spec.leaves_);
  spec.models_.atmosphere = shape.us1976        ? AtmosphereModel::kUs1976
                            : shape.exponential ? AtmosphereModel::kExponential
                                                : AtmosphereModel::kConstant;
  spec.models_.gravity =
      shape.inverse_square ? GravityModel::kInverseSquare : GravityModel::kConstant;
  spec.models_.optimal_method = shape.optimal_method == "direct" ? OptimalMethod::kDirect
                                : shape.optimal_method == "both" ? OptimalMethod::kBoth
                                                                 : OptimalMethod::kIndirect;
  spec.resolved_ = spec_reader::resolved_document(spec.leaves_, r, shape, spec.models_);
  if (const ordered_json* d = r.find("dispersion")) {
    for (const auto& [path, dist] : d->items())
      spec.dispersion_.emplace_back(path, dist.get<std::string>());
    spec.resolved_["dispersion"] = *d;
  }
  spec.notes_ = spec_reader::reader_notes(r, shape);
  spec.check_cases();
  return spec;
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

// The inputs of the case of the leaves at their picks.
CaseSpec case_spec_of(const std::vector<Spec::Leaf>& leaves, const std::vector<std::size_t>& pick,
                      const ModelSpec& models) {
  CaseInputs inputs;
  for (std::size_t i = 0; i < leaves.size(); ++i)
    inputs.*leaves[i].input = leaves[i].values[pick[i]];
  return case_spec_from(inputs, models);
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
    const LeafDef* def = spec_reader::numeric_leaf(path);
    if (leaf == leaves.end() || def == nullptr) {
      throw UsageError(fmt::format(
          "{}: {} is no numeric leaf of this spec (give it a nominal value in the spec)", origin,
          path));
    }
    if (!spec_reader::satisfies(def->rule, value)) {
      throw SpecError(origin, leaf->pointer, fmt::format("{}", value), def->rule_broken());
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

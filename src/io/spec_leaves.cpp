// The leaves read: each numeric leaf's values checked against its rule or its default, the Cd
// table (inline or a file's), the motor file (a .eng file's masses become leaves), the notes on
// what was assumed, and the resolved document (every leaf with its values, defaults included).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/io/drag_file.hpp"
#include "apogee/io/input_file.hpp"
#include "apogee/io/motor_file.hpp"
#include "apogee/models/drag.hpp"
#include "spec_reader.hpp"

namespace apogee::spec_reader {
namespace {

Spec::Leaf leaf_of(const LeafDef& d, std::string source, std::vector<double> values) {
  return {d.path(), d.pointer(), std::move(source), std::move(values), d.input};
}

// The member of `doc` at the leaf's path, created when missing.
ordered_json& member_at(ordered_json& doc, const LeafDef& d) {
  return *d.section ? doc[d.section][d.key] : doc[d.key];
}

// The path a file leaf gives (`given`) as opened: relative to the spec file's folder when the
// file gives it, to the current directory when a --set, standard input or the embedded spec does.
std::string file_path(const Reader& r, const LeafDef& d, const std::string& given) {
  const bool from_file = r.source_of(d.pointer()) == r.source && r.source != kStandardInputName &&
                         r.source != kEmbeddedSpecName;
  if (!from_file || std::filesystem::path(given).is_absolute())
    return given;
  return (std::filesystem::path(r.source).parent_path() / given).lexically_normal().string();
}

// The text of the file at `path`, which the value `given` at `pointer` names; `kind` says what it
// is ("motor file"). @throw SpecError naming the pointer and the file when it cannot be read.
std::string leaf_file_text(const Reader& r, const std::string& pointer, const ordered_json& given,
                           const std::string& path, const char* kind, std::size_t max_bytes) {
  try {
    return read_input_file(path, fmt::format("a {}", kind).c_str(), max_bytes);
  } catch (const SpecError& e) {
    throw SpecError(r.source_of(pointer), pointer, show(given),
                    fmt::format("the {} {}: {}", kind, e.source(), e.rule()));
  }
}

// vehicle.drag_coefficient as the path of a Cd(Mach) file.
void read_cd_file(const Reader& r, ModelSpec& models) {
  const LeafDef& d = leaf(&CaseInputs::drag_coefficient);
  const ordered_json& given = *r.find(d);
  const std::string& name = given.get_ref<const std::string&>();
  if (name.empty()) {
    throw SpecError(r.source_of(d.pointer()), d.pointer(), show(given),
                    "expected a number, a Cd table or the path of a Cd(Mach) file (a non-empty "
                    "string)");
  }
  const std::string path = file_path(r, d, name);
  DragFile f = parse_drag_file(
      leaf_file_text(r, d.pointer(), given, path, "Cd(Mach) file", kMaxDragFileBytes),
      quoted_text(path));
  models.cd_mach = std::move(f.mach);
  models.cd_table = std::move(f.cd);
}

}  // namespace

void read_cd_table(const Reader& r, ModelSpec& models) {
  const LeafDef& d = leaf(&CaseInputs::drag_coefficient);
  const std::string pointer = d.pointer();
  const ordered_json& t = *r.find(d);
  if (t.is_string()) {
    read_cd_file(r, models);
    return;
  }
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

void read_wind_table(const Reader& r, ModelSpec& models) {
  const LeafDef& d = leaf(&CaseInputs::wind_speed_m_s);
  const std::string pointer = d.pointer();
  const ordered_json& t = *r.find(d);
  const std::string src = r.source_of(pointer);
  check_object_keys(t, {"altitude_m", "speed_m_s"}, "in a wind table", src, pointer);
  for (const char* k : {"altitude_m", "speed_m_s"}) {
    if (!t.contains(k) || !t[k].is_array()) {
      throw SpecError(src, pointer + (t.contains(k) ? std::string("/") + k : ""),
                      t.contains(k) ? show(t[k]) : show(t),
                      fmt::format("a wind table is {{\"altitude_m\": [...], \"speed_m_s\": "
                                  "[...]}}; \"{}\" must be a list of numbers",
                                  k));
    }
    auto& out = std::string(k) == "altitude_m" ? models.wind_altitude_m : models.wind_table_m_s;
    for (std::size_t i = 0; i < t[k].size(); ++i)
      out.push_back(finite_number(t[k][i], src, fmt::format("{}/{}/{}", pointer, k, i)));
  }
  std::size_t bad = 0;
  if (auto problem = wind_table_problem(models.wind_altitude_m, models.wind_table_m_s, &bad)) {
    const bool row = models.wind_altitude_m.size() == models.wind_table_m_s.size() &&
                     models.wind_altitude_m.size() >= 2;
    throw SpecError(src, row ? fmt::format("{}/altitude_m/{}", pointer, bad) : pointer,
                    row ? fmt::format("{}", models.wind_altitude_m[bad]) : "", *problem);
  }
}

std::vector<Spec::MotorChoice> read_motors(const Reader& r, ModelSpec& models,
                                           std::vector<Spec::Leaf>& leaves) {
  const LeafDef& d = leaf(TextLeaf::kThrustCurve);
  const ordered_json& v = *r.find(d);
  std::vector<Spec::MotorChoice> motors;
  for (std::size_t i = 0; i < (v.is_array() ? v.size() : 1); ++i) {
    const ordered_json& given = v.is_array() ? v[i] : v;
    const std::string pointer = v.is_array() ? fmt::format("{}/{}", d.pointer(), i) : d.pointer();
    const std::string path = file_path(r, d, given.get<std::string>());
    const std::string shown = quoted_text(path);
    MotorFile m =
        parse_motor_file(leaf_file_text(r, pointer, given, path, "motor file", kMaxMotorFileBytes),
                         *motor_file_format(path), shown);
    motors.push_back({given.get<std::string>(),
                      std::make_shared<const ThrustCurve>(std::move(m.curve)), m.name, shown,
                      m.propellant_mass_kg, m.total_mass_kg, m.diameter_m, m.length_m});
  }
  motors.front().put_into(models);
  if (motors.size() > 1)
    return motors;
  if (const Spec::MotorChoice& m = motors.front(); m.propellant_mass_kg) {
    leaves.push_back(
        leaf_of(leaf(&CaseInputs::motor_propellant_mass_kg), m.file, {*m.propellant_mass_kg}));
    leaves.push_back(leaf_of(leaf(&CaseInputs::motor_mass_kg), m.file, {*m.motor_mass_kg}));
  }
  return {};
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
  for (const std::string& name : top_level_text_names()) {  // "description", as given or set
    if (const ordered_json* text = r.find(name))
      resolved[name] = *text;
  }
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
  if (shape.cd_file) {  // the file named as given, as the motor's
    member_at(resolved, leaf(&CaseInputs::drag_coefficient)) =
        *r.find(leaf(&CaseInputs::drag_coefficient));
  } else if (shape.cd_table) {
    member_at(resolved, leaf(&CaseInputs::drag_coefficient)) = {{"mach", models.cd_mach},
                                                                {"cd", models.cd_table}};
  }
  if (shape.wind_table) {
    member_at(resolved, leaf(&CaseInputs::wind_speed_m_s)) = {
        {"altitude_m", models.wind_altitude_m}, {"speed_m_s", models.wind_table_m_s}};
  }
  if (shape.thrust_curve) {
    const LeafDef& curve = leaf(TextLeaf::kThrustCurve);
    member_at(resolved, curve) = *r.find(curve);
  }
  return resolved;
}

}  // namespace apogee::spec_reader

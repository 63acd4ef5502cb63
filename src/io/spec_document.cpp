// The document and its shape: which sections and keys it holds (known ones only, each section
// an object, the "dispersion" section's members naming numeric leaves) and, read from them before
// the leaves, the model choices and the alternatives it gives (spec_reader.hpp's Shape).

#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apogee/case/dispersion.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/motor_file.hpp"
#include "spec_reader.hpp"

namespace apogee::spec_reader {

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

// The "dispersion" section (docs/reference/dispersion.md): numeric leaves by dotted path, each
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
      parse_distribution(dist.get<std::string>(), 1.0);  // the rules; `nominal` read at run time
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

// One path of engine.thrust_curve (at `at`): a string naming a .eng or .csv file; its format
// ("eng" or "csv").
std::string motor_format_of(const Reader& r, const ordered_json& v, const std::string& at) {
  const std::string src = r.source_of(leaf(TextLeaf::kThrustCurve).pointer());
  if (!v.is_string() || v.get<std::string>().empty()) {
    throw SpecError(
        src, at, show(v),
        fmt::format("expected the path of a motor file (a non-empty string{}), got {}",
                    at == leaf(TextLeaf::kThrustCurve).pointer() ? " or a list of them" : "",
                    type_name(v)));
  }
  auto format = motor_file_format(v.get<std::string>());
  if (!format) {
    throw SpecError(src, at, show(v),
                    "a motor file is a RASP .eng file or a .csv of time_s,thrust_N (named by its "
                    "extension)");
  }
  return *format;
}

// engine.thrust_curve: a path, or a non-empty list of paths (a catalogue, swept); their format,
// one for the whole list.
std::string motor_format(const Reader& r) {
  const LeafDef& d = leaf(TextLeaf::kThrustCurve);
  const ordered_json& v = *r.find(d);
  if (!v.is_array())
    return motor_format_of(r, v, d.pointer());
  if (v.empty())
    throw SpecError(r.source_of(d.pointer()), d.pointer(), "[]",
                    "a list of motors must not be empty");
  std::string format;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string at = fmt::format("{}/{}", d.pointer(), i);
    const std::string f = motor_format_of(r, v[i], at);
    if (i > 0 && f != format) {
      throw SpecError(r.source_of(d.pointer()), at, show(v[i]),
                      "a list of motors is all .eng files or all .csv files (the masses come "
                      "from the .eng headers or from the spec)");
    }
    format = f;
  }
  return format;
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
  s.cd_file = cd != nullptr && cd->is_string();
  s.cd_table = s.cd_file ||
               (cd != nullptr && cd->is_object() && (cd->contains("mach") || cd->contains("cd")));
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
  s.plane = r.present("launch") || r.present("wind");
  const ordered_json* wind = r.find(leaf(&In::wind_speed_m_s));
  s.wind_table = wind != nullptr && wind->is_object();
  s.windy = wind != nullptr && !(wind->is_number() && wind->get<double>() == 0.0);
  s.stability = r.present(&In::normal_force_slope_per_rad) || r.present(&In::static_margin_cal) ||
                r.present(&In::pitch_damping_m2) || r.present(&In::pitch_inertia_kg_m2);
  return s;
}

}  // namespace apogee::spec_reader

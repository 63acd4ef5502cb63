// The spec (spec.hpp): the reader's steps in order (spec_reader.hpp), and the sweep: the cases
// as the cartesian product of the swept leaves, each case's inputs handed to case_spec_from.

#include "apogee/io/spec.hpp"

#include <algorithm>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "apogee/case/case_inputs.hpp"
#include "apogee/case/plausibility.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/input_file.hpp"
#include "spec_reader.hpp"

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

namespace {

// Every value the leaf of `input` takes in the spec's cases (none when it has no such leaf).
std::vector<double> values_of(const std::vector<Spec::Leaf>& leaves,
                              std::optional<double> CaseInputs::*input) {
  const auto it = std::find_if(leaves.begin(), leaves.end(),
                               [&](const Spec::Leaf& l) { return l.input == input; });
  return it == leaves.end() ? std::vector<double>{} : it->values;
}

}  // namespace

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
    } else if (shape.wind_table && d.input == &CaseInputs::wind_speed_m_s) {
      spec_reader::read_wind_table(r, spec.models_);
    } else if (auto leaf = spec_reader::read_leaf(r, shape, d)) {
      if (leaf->values.size() > 1)
        spec.swept_.push_back(spec.leaves_.size());
      spec.leaves_.push_back(std::move(*leaf));
    }
  }
  if (shape.thrust_curve)
    spec.motors_ = spec_reader::read_motors(r, spec.models_, spec.leaves_);
  spec.models_.atmosphere = shape.us1976        ? AtmosphereModel::kUs1976
                            : shape.exponential ? AtmosphereModel::kExponential
                                                : AtmosphereModel::kConstant;
  spec.models_.plane = shape.plane;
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
  for (std::string& note : plausibility_notes(values_of(spec.leaves_, &CaseInputs::diameter_m),
                                              values_of(spec.leaves_, &CaseInputs::dry_mass_kg)))
    spec.notes_.push_back(std::move(note));
  spec.check_cases();
  return spec;
}

std::size_t Spec::case_count() const {
  std::size_t n = sweeps_motors() ? motors_.size() : 1;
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
  if (sweeps_motors())
    paths.push_back(spec_reader::leaf(spec_reader::TextLeaf::kThrustCurve).path());
  return paths;
}

void Spec::MotorChoice::put_into(ModelSpec& models) const {
  models.thrust_curve = curve;
  models.motor_name = name;
  models.motor_file = file;
  models.motor_diameter_m = diameter_m;
  models.motor_length_m = length_m;
}

void Spec::check_cases() const {
  spec_reader::check_case_rules(leaves_, models_);
}

// ---- one case ---------------------------------------------------------------------------------
namespace {

// The inputs of the case of the leaves at their picks; with `motor`, the case flies that motor of
// the list (its curve, a .eng header's masses).
CaseSpec case_spec_of(const std::vector<Spec::Leaf>& leaves, const std::vector<std::size_t>& pick,
                      const ModelSpec& models, const Spec::MotorChoice* motor = nullptr) {
  CaseInputs inputs;
  for (std::size_t i = 0; i < leaves.size(); ++i)
    inputs.*leaves[i].input = leaves[i].values[pick[i]];
  if (motor == nullptr)
    return case_spec_from(inputs, models);
  ModelSpec flown = models;
  motor->put_into(flown);
  if (motor->propellant_mass_kg) {
    inputs.motor_propellant_mass_kg = motor->propellant_mass_kg;
    inputs.motor_mass_kg = motor->motor_mass_kg;
  }
  return case_spec_from(inputs, flown);
}

}  // namespace

Case Spec::at(std::size_t index) const {
  Case c;
  c.index = index;
  // Mixed-radix decoding, the last swept leaf varying fastest.
  std::vector<std::size_t> pick(leaves_.size(), 0);
  std::size_t rest = index;
  const MotorChoice* motor = nullptr;
  if (sweeps_motors()) {  // the last swept leaf
    motor = &motors_[rest % motors_.size()];
    rest /= motors_.size();
  }
  for (auto it = swept_.rbegin(); it != swept_.rend(); ++it) {  // NOLINT(modernize-loop-convert)
    const std::size_t k = leaves_[*it].values.size();
    pick[*it] = rest % k;
    rest /= k;
  }
  for (std::size_t i : swept_) {
    c.parameters.emplace_back(leaves_[i].path, leaves_[i].values[pick[i]]);
  }
  if (motor != nullptr)
    c.text_parameters.emplace_back(spec_reader::leaf(spec_reader::TextLeaf::kThrustCurve).path(),
                                   motor->given);
  c.spec = case_spec_of(leaves_, pick, models_, motor);
  return c;
}

std::optional<double> Spec::value(const std::string& path) const {
  const auto leaf =
      std::find_if(leaves_.begin(), leaves_.end(), [&](const Leaf& l) { return l.path == path; });
  if (leaf == leaves_.end() || leaf->values.size() != 1)
    return std::nullopt;
  return leaf->values.front();
}

Case Spec::sample(const CaseParameters& values, const std::string& origin) const {
  if (const auto swept = swept_paths(); !swept.empty()) {
    const std::string& path = swept.front();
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
    if (def == nullptr) {
      std::vector<std::string> numeric;
      for (const LeafDef& d : spec_reader::schema_leaves()) {
        if (d.type == spec_reader::Type::kNumber)
          numeric.push_back(d.path());
      }
      const std::string near = closest_name(path, numeric);
      throw UsageError(
          fmt::format("{}: unknown numeric leaf \"{:.100}\"{}", origin, path,
                      near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near)));
    }
    if (leaf == leaves.end()) {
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

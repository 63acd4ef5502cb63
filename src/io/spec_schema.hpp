#pragma once
// The spec's schema (docs/reference/spec.md): one table, one row per leaf, with the leaf's
// path, type, rule, default and the shapes it is defaulted in, and for a number the CaseInputs
// member its value goes to; the sections and top-level keys around them. Read by the checks of
// the document's structure, --set/--unset, the leaves' reader and the rules between leaves,
// which name a numeric leaf by its CaseInputs member. Not part of the API.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "apogee/case/case_inputs.hpp"

namespace apogee::spec_reader {

struct Shape;  // spec_reader.hpp

//! A rule or a default that holds in every shape.
inline bool always(const Shape& /*shape*/) {
  return true;
}

//! A numeric leaf's name in the rules: the member of CaseInputs its value goes to.
using Input = std::optional<double> CaseInputs::*;

//! The leaves that are no numbers.
enum class TextLeaf { kNone, kAtmosphereModel, kGravityModel, kOptimalMethod, kThrustCurve };

//! What a leaf's value is.
enum class Type {
  kNumber,     //!< a number, a list or a range (swept)
  kModelName,  //!< one of `choices`, the first the default
  kFile,       //!< a path, relative to the spec file's folder (docs/reference/motors.md)
};

//! The rule every value of a numeric leaf must satisfy.
enum class Rule {
  kPositive,        //!< > 0
  kNonNegative,     //!< >= 0
  kGreaterThanOne,  //!< > 1
  kIntervals,       //!< integer in [2, 1e8]
  kFraction,        //!< in (0, 1]
  kTolerance,       //!< in [1e-15, 1e-2]
  kOdeRtol,         //!< in [1e-13, 1e-3]
  kOdeAtol,         //!< in [1e-13, 1]
  kLaunchAltitude,  //!< in [-5000, 1e6)
  kElevation,       //!< in (0, 90]
  kFinite,          //!< any finite number
};

//! A row of the schema.
struct LeafDef {
  const char* section = "";  //!< "" for top-level keys
  const char* key = "";
  Input input = nullptr;  //!< a number's member of CaseInputs; nullptr for the other types
  Rule rule = Rule::kPositive;
  //! The default, read from the struct the leaf belongs to; nullptr: none (required or optional)
  double (*default_value)() = nullptr;
  //! Whether the default applies (when the leaf is absent) to a spec of this shape
  bool (*defaulted)(const Shape&) = nullptr;
  Type type = Type::kNumber;
  TextLeaf text = TextLeaf::kNone;         //!< the name of a leaf of the other types
  std::span<const char* const> choices{};  //!< kModelName: the valid names

  std::string path() const;     //!< dotted path, e.g. "vehicle.mass_ratio"
  std::string pointer() const;  //!< JSON pointer, e.g. "/vehicle/mass_ratio"
  //! "KEY RULE": what a value out of range breaks ("mass_ratio must be > 1").
  std::string rule_broken() const;
};

//! The rows, numeric leaves first in schema order (= sweep order), then the others.
std::span<const LeafDef> schema_leaves();
//! The row of a numeric leaf.
const LeafDef& leaf(Input input);
//! The row of a leaf of the other types.
const LeafDef& leaf(TextLeaf text);
//! The row of the numeric leaf at a dotted path, or nullptr.
const LeafDef* numeric_leaf(const std::string& path);
//! True when `x` satisfies `rule`.
bool satisfies(Rule rule, double x);

//! A top-level section.
struct SectionDef {
  const char* name;
  bool required;  //!< the spec must give it
};
//! The sections, in the order messages list them.
std::span<const SectionDef> schema_sections();
bool is_section(const std::string& name);
//! A top-level key that holds text, no leaf ("description").
bool is_top_level_text(const std::string& name);
//! A leaf of the schema (any type): `key` of `section` ("": a top-level key).
bool is_leaf(const std::string& section, const std::string& key);
//! The keys of `section` in schema order ("": the top-level leaves, sections and text keys).
std::vector<std::string> section_keys(const std::string& section);
//! The paths of every leaf, in schema order.
std::vector<std::string> leaf_paths();
//! The top-level text keys ("description").
std::vector<std::string> top_level_text_names();
//! The top-level keys that are no leaves: the sections and the text keys.
std::vector<std::string> top_level_names();
//! A key an earlier version read: the rule says what replaced it (not a near miss).
std::optional<std::string> retired_key_rule(const std::string& path);

}  // namespace apogee::spec_reader

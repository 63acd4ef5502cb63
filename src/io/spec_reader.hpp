#pragma once
// The spec reader's steps and what they share (the document being read, its shape, how messages
// point at and quote values), each step in a file of its own: spec_overrides.cpp (--unset and
// --set), spec_document.cpp (structure and shape), spec_rules.cpp (the rules between keys and
// between values), spec_leaves.cpp (leaves, defaults, the Cd table, the motor, the resolved
// document), spec_values.cpp (a leaf's values), spec.cpp (the steps in order, the sweep). Not
// part of the API (include/apogee/io/spec.hpp is).

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/io/spec.hpp"
#include "spec_schema.hpp"

namespace apogee::spec_reader {

using nlohmann::ordered_json;

//! A JSON-pointer reference token (RFC 6901): "~" -> "~0", "/" -> "~1".
std::string escape_token(const std::string& key);
//! The JSON pointer of a dotted path: "vehicle.mass_ratio" -> "/vehicle/mass_ratio".
std::string pointer_of(const std::string& path);
//! A value as messages quote it: JSON, cut to 60 characters; non-finite numbers by name.
std::string show(const ordered_json& v);
//! The JSON type of `v` as messages name it: "a number", "a list", ...
std::string type_name(const ordered_json& v);
//! `names` separated by ", ".
std::string joined(const std::vector<std::string>& names);

//! The document being read, after the --set overrides, and which --set wrote each pointer.
struct Reader {
  ordered_json doc;
  std::string source;                                            //!< the file (or embedded spec)
  std::vector<std::pair<std::string, std::string>> set_sources;  //!< pointer, "--set ..."

  //! The value at a dotted path ("gravity_m_s2", "engine.gamma", or a section name), or null.
  const ordered_json* find(const std::string& path) const;
  const ordered_json* find(const LeafDef& leaf) const { return find(leaf.path()); }
  bool present(const std::string& path) const { return find(path) != nullptr; }
  bool present(const LeafDef& leaf) const { return find(leaf) != nullptr; }
  bool present(Input input) const { return present(leaf(input)); }
  //! The source that gave `pointer`: the last --set that wrote it, else the file.
  std::string source_of(const std::string& pointer) const;
  //! The first of `pointers` written by a --set (the source to blame), else the file.
  std::string blame(const std::vector<std::string>& pointers) const;
};

//! The spec's shape, read before its leaves: the model choices and which alternatives it
//! gives. The cross-field rules and the defaults depend on it.
struct Shape {
  std::string atmosphere_model;  //!< "constant", "exponential" or "us1976"
  std::string gravity_model;     //!< "constant" or "inverse_square"
  std::string optimal_method;    //!< solver.optimal_method: "indirect", "direct" or "both"
  bool optimal_method_given = false;
  bool us1976 = false;
  bool exponential = false;
  bool gravity_section = false;  //!< a "gravity" section (instead of "gravity_m_s2")
  bool inverse_square = false;
  bool cd_table = false;  //!< vehicle.drag_coefficient is a Cd(Mach) table
  bool cd_file = false;   //!< ... given as the path of a Cd(Mach) file (io/drag_file.hpp)
  //! No chamber state: engine.jet_velocity_m_s, engine.isp_s or engine.thrust_curve given
  bool direct_jet = false;
  bool isp = false;              //!< engine.isp_s given
  bool thrust_curve = false;     //!< engine.thrust_curve given (a motor file)
  bool eng_motor = false;        //!< ... and it names a RASP .eng file (it gives the masses)
  bool has_molar_mass = false;   //!< engine.molar_mass_kg_kmol given
  bool has_density = false;      //!< atmosphere.density_kg_m3 given
  bool has_temperature = false;  //!< atmosphere.temperature_K given
  bool paper = false;            //!< every model the paper's
  bool plane = false;            //!< a "launch" or "wind" section: the flight in the launch plane
  bool wind_table = false;       //!< wind.speed_m_s is a table of rows by altitude
  bool windy = false;            //!< wind.speed_m_s given, not the number 0
  bool stability = false;        //!< any of the vehicle's stability keys given
};

// ---- --unset and --set (spec_overrides.cpp) ----

//! Removes the keys of the --unset paths from `doc`, in order. @throw SpecError naming the
//! --unset: a path the schema does not know, or a key the document does not hold.
void apply_removals(ordered_json& doc, const std::vector<std::string>& removals);
//! Writes the --set overrides into `doc`, in order (PATH=null removes the key); returns which
//! --set gave each pointer, in order. @throw SpecError naming the --set at fault.
std::vector<std::pair<std::string, std::string>> apply_overrides(
    ordered_json& doc, const std::string& source, const std::vector<std::string>& overrides);

// ---- the document (spec_document.cpp) ----

//! Structure: a JSON object of known sections and keys only, each section an object; the
//! "dispersion" section's members name numeric leaves and their distributions.
//! @throw SpecError naming the key at fault.
void check_structure(const Reader& r);
//! The model choices and the alternatives given. @throw SpecError for a bad model name or
//! motor file name.
Shape read_shape(const Reader& r);

// ---- the rules between keys and between values (spec_rules.cpp) ----

//! The rules between the keys present (docs/reference/spec.md), in the order they are
//! checked. @throw SpecError for the first rule broken.
void check_cross_rules(const Reader& r, const Shape& shape);
//! The rules between the values of the leaves, for every case of the sweep.
//! @throw SpecError for the first rule broken.
void check_case_rules(const std::vector<Spec::Leaf>& leaves, const ModelSpec& models);

// ---- a leaf's values (spec_values.cpp) ----

//! A finite JSON number. @throw SpecError naming `source` and `pointer` otherwise.
double finite_number(const ordered_json& v, const std::string& source, const std::string& pointer);
//! The values of a numeric leaf: a number, a non-empty list of numbers, or a range object.
//! @throw SpecError naming `source` and the pointer at fault.
std::vector<double> leaf_values(const ordered_json& v, const std::string& source,
                                const std::string& pointer);
//! Rejects keys of `object` other than `valid`, suggesting the closest ("in a range", ...).
void check_object_keys(const ordered_json& object, const std::vector<std::string>& valid,
                       const std::string& what, const std::string& source,
                       const std::string& pointer);

// ---- leaves, defaults and the resolved document (spec_leaves.cpp) ----

//! A numeric leaf given in the spec (its values checked against its rule), or defaulted, or
//! absent.
std::optional<Spec::Leaf> read_leaf(const Reader& r, const Shape& shape, const LeafDef& d);
//! vehicle.drag_coefficient as a Cd(Mach) table, inline or the file it names, into
//! models.cd_mach and models.cd_table.
void read_cd_table(const Reader& r, ModelSpec& models);
//! wind.speed_m_s as a table {"altitude_m": [...], "speed_m_s": [...]} into models.wind_*.
//! @throw SpecError naming the row at fault.
void read_wind_table(const Reader& r, ModelSpec& models);
//! Reads the motor files of engine.thrust_curve (a path or a list of paths) and puts the first
//! motor into `models`. One motor: a .eng file's masses become the leaves
//! engine.propellant_mass_kg and engine.motor_mass_kg, their source the file, and the list
//! returned is empty; a list of motors (swept) is returned, each with its own masses.
std::vector<Spec::MotorChoice> read_motors(const Reader& r, ModelSpec& models,
                                           std::vector<Spec::Leaf>& leaves);
//! The notes on what was assumed (Spec::notes).
std::vector<std::string> reader_notes(const Reader& r, const Shape& shape);
//! The resolved document: every leaf with its values, defaults included (Spec::resolved).
ordered_json resolved_document(const std::vector<Spec::Leaf>& leaves, const Reader& r,
                               const Shape& shape, const ModelSpec& models);

}  // namespace apogee::spec_reader

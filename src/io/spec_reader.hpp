#pragma once
// Internals of the spec reader shared by src/io/spec.cpp, src/io/spec_rules.cpp and
// src/io/spec_json.cpp; not part of the API (include/apogee/io/spec.hpp is).

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/io/spec.hpp"

namespace apogee::spec_reader {

using nlohmann::ordered_json;

//! A JSON-pointer reference token (RFC 6901): "~" -> "~0", "/" -> "~1".
std::string escape_token(const std::string& key);
//! The JSON pointer of a dotted path: "vehicle.mass_ratio" -> "/vehicle/mass_ratio".
std::string pointer_of(const std::string& path);
//! A value as messages quote it: JSON, cut to 60 characters; non-finite numbers by name.
std::string show(const ordered_json& v);

//! The document being read, after the --set overrides, and which --set wrote each pointer.
struct Reader {
  ordered_json doc;
  std::string source;                                            //!< the file (or embedded spec)
  std::vector<std::pair<std::string, std::string>> set_sources;  //!< pointer, "--set ..."

  //! The value at a dotted path ("gravity_m_s2", "engine.gamma", or a section name), or null.
  const ordered_json* find(const std::string& path) const;
  bool present(const std::string& path) const { return find(path) != nullptr; }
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
  //! No chamber state: engine.jet_velocity_m_s, engine.isp_s or engine.thrust_curve given
  bool direct_jet = false;
  bool isp = false;              //!< engine.isp_s given
  bool thrust_curve = false;     //!< engine.thrust_curve given (a motor file)
  bool eng_motor = false;        //!< ... and it names a RASP .eng file (it gives the masses)
  bool has_molar_mass = false;   //!< engine.molar_mass_kg_kmol given
  bool has_density = false;      //!< atmosphere.density_kg_m3 given
  bool has_temperature = false;  //!< atmosphere.temperature_K given
  bool paper = false;            //!< every model the paper's
};

//! The rules between the keys present (README "The rocket spec"), in the order they are
//! checked. @throw SpecError for the first rule broken.
void check_cross_rules(const Reader& r, const Shape& shape);

//! The rules between the values of the leaves, for every case of the sweep.
//! @throw SpecError for the first rule broken.
void check_case_rules(const std::vector<Spec::Leaf>& leaves, const ModelSpec& models);

}  // namespace apogee::spec_reader

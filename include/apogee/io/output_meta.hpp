#pragma once
// What every output shares: the `meta` block (schema, tool, spec, sweep, solvers, assumptions,
// the fields `compare` ignores), a case's head (case, parameters, status) and derived values.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/case/case_spec.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {

//! The output schemas (docs/reference/outputs.md) and their versions; a version is bumped when
//! a key of that schema is renamed or removed.
inline constexpr const char* kSimulateSchema = "apogee.simulate";
inline constexpr const char* kCurveSchema = "apogee.curve";
inline constexpr const char* kDispersionSchema = "apogee.dispersion";
inline constexpr const char* kSizeSchema = "apogee.size";
int schema_version(const std::string& schema);

//! The bookkeeping fields of a schema's output (meta.bookkeeping, what `compare` ignores): the
//! meta block's own, and those its description flags (optimize's, and simulate's whose
//! `optimal` is optimize's); the meta block's own only for any other schema.
std::vector<std::string> bookkeeping_fields(const std::string& schema);

//! The `meta` block: schema, tool version, spec source, sweep, solvers, assumptions, the
//! resolved spec and, for models other than the paper's, the models.
nlohmann::ordered_json meta_json(const Spec& spec, const std::string& schema);
//! A number for JSON, null for NaN (a quantity with no value).
nlohmann::ordered_json number_or_null(double x);
//! A number for CSV (shortest round-trip form), empty for NaN.
std::string number_or_empty(double x);

//! The first keys of a case object: case, parameters, status.
nlohmann::ordered_json case_head_json(const Case& c, const char* status);
//! `derived` quantities of a case (at launch), with the models described when given.
nlohmann::ordered_json derived_json(const CaseSpec& spec, const std::vector<std::string>& models);
//! `parameters` of a case: its swept leaves by dotted path.
nlohmann::ordered_json parameters_json(const Case& c);
//! The swept values of a case as the plain-text tables show them: numbers "{:g}", texts as
//! they are.
std::vector<std::string> parameter_cells(const Case& c);
//! ",P1,P2": the swept leaves as CSV columns after the case number.
std::string swept_csv_names(const Spec& spec);
//! "I,V1,V2": the case number and its swept values, the start of every CSV row.
std::string csv_case_prefix(const Case& c);

}  // namespace apogee

#pragma once
// What `apogee optimize`, `simulate` and `curve` print: one writer per output and format for
// the results of case_solver.hpp, whatever the model of the case.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/case/case_solver.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {

//! Output schemas (README "Output") and their versions; a version is bumped when a key of
//! that schema is renamed or removed.
inline constexpr const char* kOptimizeSchema = "apogee.optimize";
inline constexpr const char* kSimulateSchema = "apogee.simulate";
inline constexpr const char* kCurveSchema = "apogee.curve";
//! 1 for apogee.optimize and apogee.curve; 2 for apogee.simulate (one time-series schema for
//! every strategy and model).
int schema_version(const std::string& schema);

//! The `meta` block: schema, tool version, spec source, sweep, solvers, assumptions, the
//! resolved spec and, for models other than the paper's, the models.
nlohmann::ordered_json meta_json(const Spec& spec, const std::string& schema);
//! A number for JSON, null for NaN (a quantity with no value).
nlohmann::ordered_json number_or_null(double x);
//! A number for CSV (shortest round-trip form), empty for NaN.
std::string number_or_empty(double x);

//! `derived` quantities of a case (at launch), with the models described when given.
nlohmann::ordered_json derived_json(const CaseSpec& spec, const std::vector<std::string>& models);
//! `parameters` of a case: its swept leaves by dotted path.
nlohmann::ordered_json parameters_json(const Case& c);

//! Identifier of an optimal structure in outputs, e.g. "impulse_arc_coast".
const char* structure_id(GoddardStructure s);
//! The `optimal` object of a case: the semi-analytic structure (boost end, impulse, arc) or
//! the direct method's program, with the burnout and the apogee.
nlohmann::ordered_json optimal_json(const OptimalProgram& o);

//! A search summary as JSON: NLopt status in words, code, evaluations, bounds with `unit` in
//! their keys, and the on-bound flag with its message.
nlohmann::ordered_json search_json(const SearchSummary& s, const char* unit);
//! Writes the burn and coast fields of a trajectory into `j` (keys with units).
void put_trajectory(nlohmann::ordered_json& j, const Trajectory& t);

//! One case of `apogee optimize` as JSON ("status": "ok"; only the strategies computed).
nlohmann::ordered_json optimum_json(const Case& c, const CaseResult& r);
//! A case that failed, in its place in the output: case, parameters, "status": "failed" and
//! the error message.
nlohmann::ordered_json failed_case_json(const Case& c, const std::string& error);
//! CSV of `apogee optimize`: the header line and the rows of one case (one per strategy).
std::string optimum_csv_header(const Spec& spec);
std::string optimum_csv_rows(const Case& c, const CaseResult& r);
//! The CSV row of a failed case: the case, its parameters, status "failed" and the error.
std::string failed_case_csv_row(const Case& c, const std::string& error);

//! `apogee simulate` as CSV: the header (from the first case's series: its extra columns) and
//! the rows of one case; with `summary`, one row per solution instead of the series.
std::string simulation_csv_header(const Spec& spec, const Simulation& first, bool summary);
std::string simulation_csv_rows(const Case& c, Strategy strategy, const Simulation& sim,
                                bool summary);
//! One case of `apogee simulate` as JSON (the series omitted with `summary`).
nlohmann::ordered_json simulation_json(const Case& c, Strategy strategy, const Simulation& sim,
                                       bool summary);

//! The CSV row of a failed case of `simulate` or `curve` under `header`: the case, its
//! parameters, the strategy, empty columns, status "failed" and the error.
std::string failed_rows_csv(const Case& c, Strategy strategy, const std::string& header,
                            const std::string& error);

//! `apogee curve` as CSV (header and the rows of one case) and one case as JSON.
std::string curve_csv_header(const Spec& spec, Strategy strategy);
std::string curve_csv_rows(const Case& c, Strategy strategy, const Curve& curve);
nlohmann::ordered_json curve_json(const Case& c, Strategy strategy, const Curve& curve);

}  // namespace apogee

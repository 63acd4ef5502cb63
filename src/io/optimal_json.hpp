#pragma once
// The optimal program's own fields in `optimize` and `simulate` JSON, by the method that found
// it (JSON only: phases, conditions and iterations do not fit one CSV row); internal to io.

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "apogee/case/case_result.hpp"

namespace apogee {

//! Identifier of a semi-analytic structure in outputs, e.g. "impulse_arc_coast".
const char* structure_id(GoddardStructure s);
//! The structure of the program `o` found, in words ("impulse_arc_coast", ...).
std::string structure_of(const OptimalProgram& o);
//! The method's own keys (the boost, the arcs, the phases, the conditions, the Newton
//! iteration or the direct method's program), written into the `optimal` object beside the
//! common fields of optimize_fields.cpp.
nlohmann::ordered_json method_json(const OptimalProgram& o);
//! The direct method as the check of another method (optimal.direct_check), or null.
nlohmann::ordered_json direct_check_json(const OptimalProgram& o);
//! The number of flights or right-hand-side evaluations the method took, and the status it
//! ended with, for the CSV's search columns; the semi-analytic structures have none (0, "").
long long method_evaluations(const OptimalProgram& o);
std::string_view method_status(const OptimalProgram& o);
//! Why the optimal program breaks the limits it breaks (optimal.limits_message), or empty.
std::string limits_message(const OptimalProgram& o);

}  // namespace apogee

#pragma once
// What the files of `apogee optimize`'s output share (optimize_rows.cpp: the rows;
// optimize_blocks.cpp: the JSON-only blocks; optimize_fields.cpp: the description;
// optimize_output.cpp: the writers). Not part of the API (include/apogee/io/optimize_output.hpp
// is).

#include <limits>

#include <nlohmann/json.hpp>

#include "apogee/io/optimize_output.hpp"

namespace apogee::optimize_parts {

//! The optimal apogee of a case whose optimal program was not computed (no fractions of it).
inline constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();

// ---- the rows (optimize_rows.cpp) ----

//! The optimal apogee of the case for its rows' fractions, or kNotComputed.
double optimal_apogee_of(const CaseResult& r);
//! The motor's row from the strategy's row `base`: as it is, or at its best time scale (`best`).
OptimizeRow motor_row(const OptimizeRow& base, const MotorResult& m, bool best);
//! The row of an optimal program alone (simulate's `optimal` object).
OptimizeRow program_row(const OptimalProgram& o);

// ---- the JSON-only blocks (optimize_blocks.cpp); null where the row has none ----

//! The paper's checks of a simple strategy's row, or nullptr.
const ConstantQChecks* q_checks(const OptimizeRow& r);
const ApproximateFlowCheck* approximate(const OptimizeRow& r);
//! Constant q: the root of Eq. 19 and its trajectory, and the implicit scheme's flight.
nlohmann::ordered_json stationarity_root_json(const OptimizeRow& r);
nlohmann::ordered_json implicit_scheme_json(const OptimizeRow& r);
//! Constant flow: the approximate model's optimum, its root and its real flight.
nlohmann::ordered_json approximate_json(const OptimizeRow& r);
//! A simple strategy under limits: the limit that binds and the unconstrained optimum.
nlohmann::ordered_json limits_json(const OptimizeRow& r);
//! The motor's data, in its as-is row.
nlohmann::ordered_json motor_json(const OptimizeRow& r);
//! The motor's best time scale where a limit binds it: the limit, the unconstrained scale and,
//! when no scale keeps within the limits, why.
nlohmann::ordered_json best_limit_json(const OptimizeRow& r);

// ---- the description (optimize_fields.cpp) ----

//! The JSON object of a row: its fields, "{unit}" the unit of its strategy's decision.
nlohmann::ordered_json row_json(const OptimizeRow& r);

}  // namespace apogee::optimize_parts

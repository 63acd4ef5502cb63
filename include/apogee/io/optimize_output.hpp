#pragma once
// What `apogee optimize` prints (docs/reference/outputs.md): one description of a strategy's
// row (kOptimizeFields), from which each case's JSON object, the CSV rows and the plain-text
// table are written.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/case/case_solver.hpp"
#include "apogee/io/fields.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {

inline constexpr const char* kOptimizeSchema = "apogee.optimize";

//! One row of `optimize`: one strategy of one case, the motor's twice (as it is, and at its
//! best time scale), and the strategies of a case that failed as a whole.
struct OptimizeRow {
  Strategy strategy = Strategy::kConstantQ;
  const char* name = "";  //!< the CSV's strategy: the JSON name, or the motor's best row's
  StrategyStatus status = StrategyStatus::kOk;
  std::string error;  //!< failed or infeasible: why
  const StrategyOptimum* simple = nullptr;
  const OptimalProgram* optimal = nullptr;
  const MotorResult* motor = nullptr;
  bool best = false;                       //!< the motor at its best time scale
  const Trajectory* trajectory = nullptr;  //!< what the row flies (none when failed)
  const PlaneFlight* plane = nullptr;      //!< its flight in the launch plane, if it flew one
  const FlightLoads* loads = nullptr;
  const std::vector<std::string>* broken = nullptr;
  std::vector<std::string> active;     //!< the limits that bind its burn
  std::optional<std::string> warning;  //!< why the burn is impulse-like
  std::string structure;               //!< the optimal program's
  double optimal_apogee_m = 0;         //!< of the case's optimal program; NaN: not computed
  double launch_altitude_m = 0;        //!< of the site above sea level
};

//! The rows of one strategy's outcome (the motor: two), given the case's optimal apogee (NaN
//! when not computed) for the fractions and the launch site's altitude.
std::vector<OptimizeRow> rows_of(const StrategyOutcome& o, double optimal_apogee_m,
                                 double launch_altitude_m = 0.0);
//! The rows of a case.
std::vector<OptimizeRow> rows_of(const CaseResult& r);

//! Turns every strategy of `r` with a field that is not a finite number (where the field needs
//! one: a null is a value's absence) into a failure naming the field, so that the others are
//! written as usual and no NaN is ever printed as a result; with `json_blocks`, the JSON-only
//! blocks are checked too (CSV and the table print none of them). @return how many it turned.
std::size_t fail_non_finite(CaseResult& r, bool json_blocks);

//! The description: every field of a row, in JSON and CSV order.
std::span<const Field<OptimizeRow>> optimize_fields();
//! The fields that `compare` ignores in an optimize output (meta.bookkeeping).
std::vector<std::string> optimize_bookkeeping();

//! One case of `apogee optimize` as JSON: case, parameters, status ("ok"; "failed" when a
//! strategy failed), derived values and each computed strategy's object.
nlohmann::ordered_json optimum_json(const Case& c, const CaseResult& r);
//! The `optimal` object alone (simulate's).
nlohmann::ordered_json optimal_json(const OptimalProgram& o);
//! A case that failed before its strategies, in its place: case, parameters, "status":
//! "failed" and the error message.
nlohmann::ordered_json failed_case_json(const Case& c, const std::string& error);
//! CSV of `apogee optimize`: the header line and the rows of one case (one per row).
std::string optimum_csv_header(const Spec& spec);
std::string optimum_csv_rows(const Case& c, const CaseResult& r);
//! The CSV rows of a case that failed before its strategies: one per strategy of `selection`
//! the case has, each failed with the error.
std::string failed_case_csv_rows(const Case& c, const StrategySet& selection,
                                 const std::string& error);

//! The plain-text table of `optimize` (--format table), one row per case and strategy row.
class OptimizeTable {
 public:
  explicit OptimizeTable(const Spec& spec);
  void add(const Case& c, const CaseResult& r);
  void add_failed(const Case& c, const StrategySet& selection, const std::string& error);
  std::string text() const;

 private:
  void add_row(const Case& c, const OptimizeRow& row);
  bool plane_;  //!< the launch plane's columns too (Spec::flies_in_plane)
  std::vector<std::string> swept_;
  TextTable table_;
};

}  // namespace apogee

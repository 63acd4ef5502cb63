#pragma once
// What `apogee curve` prints (docs/reference/outputs.md): the apogee against the offset phi
// from the optimum (Eqs. 30-31), one description of a point (kCurveFields) for JSON, CSV and
// the plain-text table.

#include <string>

#include <nlohmann/json.hpp>

#include "apogee/case/case_solver.hpp"
#include "apogee/io/fields.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {

//! One point of a curve, of a strategy.
struct CurveRow {
  Strategy strategy;
  const CurvePoint* point;
};
std::span<const Field<CurveRow>> curve_fields();

//! `apogee curve` as CSV (the header and the rows of one case; the rows of a failed case) and
//! one case as JSON.
std::string curve_csv_header(const Spec& spec);
std::string curve_csv_rows(const Case& c, Strategy strategy, const Curve& curve);
std::string curve_failed_csv_rows(const Case& c, Strategy strategy, const std::string& error);
nlohmann::ordered_json curve_json(const Case& c, Strategy strategy, const Curve& curve);

//! The plain-text table of `curve` (--format table): one line a point.
class CurveTable {
 public:
  explicit CurveTable(const Spec& spec);
  void add(const Case& c, Strategy strategy, const Curve& curve);
  void add_failed(const Case& c, Strategy strategy, const std::string& error);
  std::string text() const;

 private:
  std::vector<std::string> prefix(const Case& c, Strategy strategy) const;
  std::size_t swept_ = 0;
  TextTable table_;
};

}  // namespace apogee

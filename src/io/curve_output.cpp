// What `apogee curve` prints, described once (kCurveFields).

#include "apogee/io/curve_output.hpp"

#include <fmt/format.h>

#include "apogee/io/csv.hpp"
#include "apogee/io/output_meta.hpp"

namespace apogee {

using nlohmann::ordered_json;

namespace {

// A point's value: null where no burn of the family reaches it.
template <std::optional<double> CurvePoint::*member>
Cell point(const CurveRow& r) {
  const auto& x = r.point->*member;
  return x ? Cell::of(*x) : Cell::null();
}

// The decision's value under its own key: only the strategy's own key is present.
template <DecisionKind kind>
Cell decision(const CurveRow& r) {
  return info(r.strategy).decision == kind ? point<&CurvePoint::decision>(r) : Cell::absent();
}

const Field<CurveRow> kCurveFields[] = {
    {.csv = "phi_percent",
     .json = "phi_percent",
     .unit = "%",
     .doc = "offset from the optimum: (q - q_opt) / q_opt (Eq. 30) or (v_r - v_r,opt) / v_r,opt "
            "(Eq. 31)",
     .get = [](const CurveRow& r) { return Cell::of(r.point->phi_percent); }},
    {.csv = "q_m_s",
     .json = "q_m_s",
     .unit = "m/s",
     .doc = "q at phi (constant q)",
     .get = decision<DecisionKind::kQ>},
    {.csv = "mass_flow_kg_s",
     .json = "mass_flow_kg_s",
     .unit = "kg/s",
     .doc = "the mass flow at phi (constant flow)",
     .get = decision<DecisionKind::kMassFlow>},
    {.csv = "burnout_velocity_m_s",
     .json = "burnout_velocity_m_s",
     .unit = "m/s",
     .doc = "velocity at burnout",
     .get = point<&CurvePoint::burnout_velocity_m_s>},
    {.csv = "apogee_m",
     .json = "apogee_m",
     .unit = "m",
     .doc = "apogee above the launch site",
     .get = point<&CurvePoint::apogee_m>},
    {.csv = "approximate_apogee_m",
     .json = "approximate_apogee_m",
     .unit = "m",
     .doc = "constant flow in the paper's model: the approximate model's apogee at the same phi "
            "about its own optimum",
     .get =
         [](const CurveRow& r) {
           return r.strategy == Strategy::kConstantMdot
                      ? point<&CurvePoint::approximate_apogee_m>(r)
                      : Cell::absent();
         }},
};

std::string prefix(const Case& c, Strategy strategy) {
  return csv_case_prefix(c) + "," + strategy_id(strategy);
}

}  // namespace

std::span<const Field<CurveRow>> curve_fields() {
  return kCurveFields;
}

std::string curve_csv_header(const Spec& spec) {
  return "case" + swept_csv_names(spec) + ",strategy" + fields_csv_header(curve_fields()) +
         ",status,error\n";
}

std::string curve_csv_rows(const Case& c, Strategy strategy, const Curve& curve) {
  std::string rows;
  for (const CurvePoint& p : curve.points) {
    rows += prefix(c, strategy);
    append_fields_csv(rows, curve_fields(), CurveRow{strategy, &p});
    rows += ",ok,\n";
  }
  return rows;
}

std::string curve_failed_csv_rows(const Case& c, Strategy strategy, const std::string& error) {
  return prefix(c, strategy) + std::string(curve_fields().size(), ',') + ",failed," +
         csv_field(error) + "\n";
}

ordered_json curve_json(const Case& c, Strategy strategy, const Curve& curve) {
  ordered_json j = case_head_json(c, "ok");
  j["strategy"] = strategy_id(strategy);
  j[strategy == Strategy::kConstantQ ? "optimum_q_m_s" : "optimum_burnout_velocity_m_s"] =
      curve.optimum;
  ordered_json rows = ordered_json::array();
  for (const CurvePoint& p : curve.points)
    rows.push_back(fields_json(curve_fields(), CurveRow{strategy, &p}, ""));
  j["points"] = std::move(rows);
  return j;
}

namespace {

std::vector<std::string> curve_headings(const Spec& spec) {
  std::vector<std::string> h = {"case"};
  for (const std::string& p : spec.swept_paths())
    h.push_back(p);
  for (const char* name : {"strategy", "phi %", "decision", "v_burnout m/s", "apogee m", "note"})
    h.emplace_back(name);
  return h;
}

}  // namespace

CurveTable::CurveTable(const Spec& spec)
    : swept_(spec.swept_paths().size()), table_(curve_headings(spec)) {
  for (std::size_t c = 0; c < swept_ + 1; ++c)
    table_.set_numeric(c, true);
  table_.set_numeric(swept_, !spec.sweeps_motors());  // the motor's file: text
  for (std::size_t c = swept_ + 2; c < swept_ + 5; ++c)
    table_.set_numeric(c, true);
}

std::vector<std::string> CurveTable::prefix(const Case& c, Strategy strategy) const {
  std::vector<std::string> cells = {std::to_string(c.index)};
  for (std::string& p : parameter_cells(c))
    cells.push_back(std::move(p));
  cells.emplace_back(info(strategy).title);
  return cells;
}

void CurveTable::add(const Case& c, Strategy strategy, const Curve& curve) {
  for (const CurvePoint& p : curve.points) {
    const CurveRow row{strategy, &p};
    std::vector<std::string> cells = prefix(c, strategy);
    cells.push_back(cell_text(Cell::of(p.phi_percent), 1, 1));
    const Cell d = point<&CurvePoint::decision>(row);
    cells.push_back(cell_text(d, 1, 4) + (d.kind == Cell::Kind::kNumber
                                              ? std::string(" ") + info(strategy).decision_unit
                                              : std::string()));
    cells.push_back(cell_text(point<&CurvePoint::burnout_velocity_m_s>(row), 1, 1));
    cells.push_back(cell_text(point<&CurvePoint::apogee_m>(row), 1, 0));
    table_.add(std::move(cells));
  }
}

void CurveTable::add_failed(const Case& c, Strategy strategy, const std::string& error) {
  std::vector<std::string> cells = prefix(c, strategy);
  cells.resize(swept_ + 6, "-");
  cells.back() = "failed: " + error.substr(0, 100);
  table_.add(std::move(cells));
}

std::string CurveTable::text() const {
  return table_.text();
}

}  // namespace apogee

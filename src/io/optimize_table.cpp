// `apogee optimize --format table`: the essentials of each case and strategy for people, read
// from optimize's description (optimize_output.hpp) and rounded for reading.

#include <span>

#include <fmt/format.h>

#include "apogee/io/optimize_output.hpp"
#include "apogee/io/output_meta.hpp"

namespace apogee {
namespace {

// The table's columns after the case, its swept values, the strategy and its decision.
constexpr TableColumn kColumns[] = {
    {"burn_time_s", "burn s", 1, 1},
    {"burnout_velocity_m_s", "v_burnout m/s", 1, 1},
    {"burnout_altitude_m", "h_burnout m", 1, 0},
    {"apogee_m", "apogee m", 1, 0},
    {"max_acceleration_g", "max accel g", 1, 1},
    {"max_dynamic_pressure_Pa", "max q kPa", 1e-3, 1},
    {"max_mach", "max Mach", 1, 2},
    {"flyable", "flyable", 1, 0},
    {"limits_active", "limit binds", 1, 0},
};
// After them, for a spec that flies in the launch plane (docs/theory/plane.md).
constexpr TableColumn kPlaneColumns[] = {
    {"downrange_at_apogee_m", "downrange m", 1, 0},
    {"rail_exit_velocity_m_s", "rail exit m/s", 1, 1},
    {"max_angle_of_attack_deg", "max AoA deg", 1, 1},
    {"impact_range_m", "impact m", 1, 0},
};

std::vector<std::string> headings(const Spec& spec) {
  std::vector<std::string> h = {"case"};
  for (const std::string& p : spec.swept_paths())
    h.push_back(p);
  h.emplace_back("strategy");
  h.emplace_back("decision");
  for (const TableColumn& c : kColumns)
    h.emplace_back(c.heading);
  if (spec.flies_in_plane()) {
    for (const TableColumn& c : kPlaneColumns)
      h.emplace_back(c.heading);
  }
  h.emplace_back("note");
  return h;
}

std::string strategy_text(const OptimizeRow& r) {
  if (r.motor)
    return r.motor->motor.name + (r.best ? ", best time scale" : "");
  return info(r.strategy).title;
}

std::string decision_text(const OptimizeRow& r) {
  if (r.optimal)
    return method_id(r.optimal->solution);
  const StrategyInfo& s = info(r.strategy);
  const Field<OptimizeRow>* f =
      field_named(optimize_fields(), s.decision_key ? s.decision_key : "");
  if (!f)
    return "-";
  const Cell c = f->get(r);
  if (c.kind != Cell::Kind::kNumber)
    return "-";
  return r.motor ? fmt::format("s = {:.4g}", c.number)
                 : fmt::format("{:.5g} {}", c.number, s.decision_unit);
}

// The row's note: why it failed, the limits it breaks, why it is not flyable, an optimum on
// the search's bound.
std::string note_text(const OptimizeRow& r) {
  constexpr std::size_t kShort = 100;
  if (!r.error.empty())
    return std::string(to_string(r.status)) + ": " + r.error.substr(0, kShort);
  if (r.broken && !r.broken->empty()) {
    std::string joined;
    for (const std::string& b : *r.broken)
      joined += (joined.empty() ? "" : ", ") + b;
    return "breaks " + joined;
  }
  if (r.warning)
    return r.warning->substr(0, kShort);
  const Field<OptimizeRow>* on_bound = field_named(optimize_fields(), "on_bound");
  const Cell c = on_bound->get(r);
  return c.kind == Cell::Kind::kFlag && c.flag ? "the optimum sits on a search bound" : "-";
}

}  // namespace

OptimizeTable::OptimizeTable(const Spec& spec)
    : plane_(spec.flies_in_plane()), swept_(spec.swept_paths()), table_(headings(spec)) {
  const std::size_t first = swept_.size() + 3;  // case, swept, strategy, decision
  for (std::size_t c = 0; c <= swept_.size(); ++c)
    table_.set_numeric(c, true);
  table_.set_numeric(swept_.size(), !spec.sweeps_motors());  // the motor's file: text
  for (std::size_t c = 0; c + 2 < std::size(kColumns); ++c)
    table_.set_numeric(first + c, true);
  for (std::size_t c = 0; plane_ && c < std::size(kPlaneColumns); ++c)
    table_.set_numeric(first + std::size(kColumns) + c, true);
}

void OptimizeTable::add_row(const Case& c, const OptimizeRow& row) {
  std::vector<std::string> cells = {std::to_string(c.index)};
  for (std::string& p : parameter_cells(c))
    cells.push_back(std::move(p));
  cells.push_back(strategy_text(row));
  cells.push_back(decision_text(row));
  auto add_cells = [&](std::span<const TableColumn> columns) {
    for (const TableColumn& col : columns) {
      const Field<OptimizeRow>* f = field_named(optimize_fields(), col.field);
      cells.push_back(cell_text(f->get(row), col.scale, col.decimals));
    }
  };
  add_cells(kColumns);
  if (plane_)
    add_cells(kPlaneColumns);
  cells.push_back(note_text(row));
  table_.add(std::move(cells));
}

void OptimizeTable::add(const Case& c, const CaseResult& r) {
  for (const OptimizeRow& row : rows_of(r))
    add_row(c, row);
}

void OptimizeTable::add_failed(const Case& c, const StrategySet& selection,
                               const std::string& error) {
  for (const Strategy s : selection.list()) {
    if (info(s).needs_motor && !c.spec.motor)
      continue;
    OptimizeRow row;
    row.strategy = s;
    row.status = StrategyStatus::kFailed;
    row.error = error;
    add_row(c, row);
  }
}

std::string OptimizeTable::text() const {
  return table_.text();
}

}  // namespace apogee

// The rows of `apogee optimize`: one per strategy of a case, the motor's two (as it is, and at its
// best time scale), each pointing into the strategy's results for the fields to read.

#include <utility>

#include "apogee/io/optimize_output.hpp"
#include "optimal_json.hpp"
#include "optimize_parts.hpp"

namespace apogee {

using Row = OptimizeRow;

namespace {

Row row_base(const StrategyOutcome& o, double optimal_apogee_m, double launch_altitude_m) {
  Row r;
  r.launch_altitude_m = launch_altitude_m;
  r.strategy = o.strategy;
  r.name = info(o.strategy).json_name;
  r.status = o.status();
  r.error = o.error();
  r.optimal_apogee_m =
      o.strategy == Strategy::kOptimal ? optimize_parts::kNotComputed : optimal_apogee_m;
  return r;
}

void simple_row(Row& r, const StrategyOptimum& s) {
  r.simple = &s;
  if (!s.infeasible()) {
    r.trajectory = &s.trajectory;
    r.plane = s.plane ? &*s.plane : nullptr;
  }
  r.loads = &s.loads;
  r.broken = &s.broken_limits;
  if (s.limited && !s.limited->active.empty())
    r.active = {s.limited->active};
}

void optimal_row(Row& r, const OptimalProgram& o) {
  r.optimal = &o;
  r.trajectory = &o.trajectory;
  r.loads = &o.loads;
  r.broken = &o.broken_limits;
  r.active = o.active_limits;
  r.structure = structure_of(o);
}

}  // namespace

namespace optimize_parts {

Row motor_row(const Row& base, const MotorResult& m, bool best) {
  Row r = base;
  r.motor = &m;
  r.best = best;
  r.trajectory = best ? &m.best.trajectory : &m.as_is.trajectory;
  const std::optional<PlaneFlight>& plane = best ? m.best.plane : m.as_is.plane;
  r.plane = plane ? &*plane : nullptr;
  r.loads = best ? &m.best_loads : &m.as_is_loads;
  r.broken = best ? &m.best_broken_limits : &m.as_is_broken_limits;
  if (best) {
    r.name = info(base.strategy).best_row_name;
    if (!m.best_active_limit.empty() && m.best_infeasible.empty())
      r.active = {m.best_active_limit};
  }
  r.warning = impulse_like(*r.loads);
  return r;
}

double optimal_apogee_of(const CaseResult& r) {
  const OptimalProgram* o = r.optimal();
  return o ? o->trajectory.apogee_m : kNotComputed;
}

Row program_row(const OptimalProgram& o) {
  Row r;
  r.strategy = Strategy::kOptimal;
  r.name = info(Strategy::kOptimal).json_name;
  r.optimal_apogee_m = kNotComputed;
  optimal_row(r, o);
  r.warning = impulse_like(o.loads);
  return r;
}

}  // namespace optimize_parts

std::vector<Row> rows_of(const StrategyOutcome& o, double optimal_apogee_m,
                         double launch_altitude_m) {
  Row r = row_base(o, optimal_apogee_m, launch_altitude_m);
  if (const auto* s = o.as<StrategyOptimum>())
    simple_row(r, *s);
  if (const auto* p = o.as<OptimalProgram>())
    optimal_row(r, *p);
  if (r.loads)
    r.warning = impulse_like(*r.loads);
  if (const auto* m = o.as<MotorResult>())
    return {optimize_parts::motor_row(r, *m, false), optimize_parts::motor_row(r, *m, true)};
  return {std::move(r)};
}

std::vector<Row> rows_of(const CaseResult& r) {
  const double h_opt = optimize_parts::optimal_apogee_of(r);
  std::vector<Row> rows;
  for (const StrategyOutcome* s : r.computed()) {
    for (Row& row : rows_of(*s, h_opt, r.launch_altitude_m))
      rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace apogee

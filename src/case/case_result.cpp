// The results of a case: statuses, the optimal method's name, the time series' rows.

#include "apogee/case/case_result.hpp"

#include <limits>

#include "apogee/core/overloaded.hpp"

namespace apogee {
const char* method_id(const OptimalSolution& s) {
  return std::visit(Overloaded{[](const GoddardResult&) { return "semi_analytic"; },
                               [](const GoddardMaxQ&) { return "semi_analytic_max_q"; },
                               [](const GeneralIndirectOptimum&) { return "indirect"; },
                               [](const GeneralShootingOptimum&) { return "shooting"; },
                               [](const GeneralDirectOptimum&) { return "direct"; }},
                    s);
}

const char* to_string(StrategyStatus s) {
  switch (s) {
    case StrategyStatus::kOk:
      return "ok";
    case StrategyStatus::kInfeasible:
      return "infeasible";
    case StrategyStatus::kFailed:
      break;
  }
  return "failed";
}

StrategyStatus StrategyOutcome::status() const {
  if (std::holds_alternative<std::string>(value))
    return StrategyStatus::kFailed;
  const auto* s = as<StrategyOptimum>();
  return s && s->infeasible() ? StrategyStatus::kInfeasible : StrategyStatus::kOk;
}

std::string StrategyOutcome::error() const {
  if (const auto* message = as<std::string>())
    return *message;
  const auto* s = as<StrategyOptimum>();
  return s && s->infeasible() ? s->limited->infeasible : std::string();
}

double StrategyOutcome::apogee_m() const {
  return std::visit(
      Overloaded{[](const std::string&) { return std::numeric_limits<double>::quiet_NaN(); },
                 [](const StrategyOptimum& s) { return s.trajectory.apogee_m; },
                 [](const OptimalProgram& o) { return o.trajectory.apogee_m; },
                 [](const MotorResult& m) { return m.as_is.trajectory.apogee_m; }},
      value);
}

std::vector<const StrategyOutcome*> CaseResult::computed() const {
  std::vector<const StrategyOutcome*> out;
  for (const auto& o : outcomes) {
    if (o)
      out.push_back(&*o);
  }
  return out;
}

std::size_t CaseResult::failed() const {
  std::size_t n = 0;
  for (const auto& o : outcomes)
    n += o && o->status() == StrategyStatus::kFailed ? 1 : 0;
  return n;
}

void TimeSeries::reserve(std::size_t n) {
  phase.reserve(n);
  for (std::vector<double>* column : {&t_s, &mass_kg, &mass_flow_kg_s, &thrust_N, &v_m_s, &h_m})
    column->reserve(n);
}

void TimeSeries::push(const char* phase_name, double t, double m, double mdot, double thrust,
                      double v, double h) {
  phase.emplace_back(phase_name);
  t_s.push_back(t);
  mass_kg.push_back(m);
  mass_flow_kg_s.push_back(mdot);
  thrust_N.push_back(thrust);
  v_m_s.push_back(v);
  h_m.push_back(h);
}

}  // namespace apogee

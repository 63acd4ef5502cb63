// The strategy registry: the one place that spells each strategy's names and decision.

#include "apogee/case/strategy.hpp"

#include <cctype>

#include "apogee/case/case_solver.hpp"

namespace apogee {

const std::array<StrategyInfo, kStrategyCount> kStrategies = {{
    {Strategy::kConstantQ, "constant_q", "constant-q", "constant q",
     "a throttled burn at constant q = sqrt((T - m g) / K), closed form Eqs. 5-9", DecisionKind::kQ,
     "q_m_s", "m/s", "m_s", false, nullptr, &CaseSolver::constant_q},
    {Strategy::kConstantMdot, "constant_mdot", "constant-mdot", "constant mass flow",
     "a constant mass flow (a solid motor's burn), implicit scheme Eq. 17", DecisionKind::kMassFlow,
     "mass_flow_kg_s", "kg/s", "kg_s", false, nullptr, &CaseSolver::constant_mdot},
    {Strategy::kOptimal, "optimal", "optimal", "optimal program",
     "the optimal thrust program over all burns (the Goddard problem)", DecisionKind::kNone,
     nullptr, nullptr, nullptr, false, nullptr, &CaseSolver::optimal},
    {Strategy::kThrustCurve, "thrust_curve", "thrust-curve", "motor",
     "the motor of engine.thrust_curve as it is, and at its best time scale",
     DecisionKind::kTimeScale, "time_scale", "", "time_scale", true, "thrust_curve_best_time_scale",
     &CaseSolver::thrust_curve},
}};

const StrategyInfo& info(Strategy s) {
  return kStrategies.at(static_cast<std::size_t>(s));
}

const char* strategy_id(Strategy s) {
  return info(s).json_name;
}

std::optional<Strategy> strategy_named(std::string_view name) {
  std::string key(name);
  for (char& ch : key)
    ch = ch == '_' ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  for (const StrategyInfo& row : kStrategies) {
    if (key == row.cli_name)
      return row.strategy;
  }
  return std::nullopt;
}

std::string cli_names(const std::vector<Strategy>& strategies, const char* last_joint) {
  std::string out;
  for (std::size_t i = 0; i < strategies.size(); ++i) {
    if (i > 0)
      out += i + 1 == strategies.size() ? std::string(" ") + last_joint + " " : ", ";
    out += info(strategies[i]).cli_name;
  }
  return out;
}

std::vector<Strategy> all_strategies() {
  std::vector<Strategy> out;
  out.reserve(kStrategies.size());
  for (const StrategyInfo& row : kStrategies)
    out.push_back(row.strategy);
  return out;
}

StrategySet StrategySet::of(const std::vector<Strategy>& strategies) {
  if (strategies.empty())
    return all();
  StrategySet out(0);
  for (Strategy s : strategies)
    out.add(s);
  return out;
}

std::vector<Strategy> StrategySet::list() const {
  std::vector<Strategy> out;
  for (const StrategyInfo& row : kStrategies) {
    if (has(row.strategy))
      out.push_back(row.strategy);
  }
  return out;
}

}  // namespace apogee

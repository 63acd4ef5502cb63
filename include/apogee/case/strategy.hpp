#pragma once
// The burn strategies, in one registry: each strategy's names (in outputs, on the command line,
// for people), the one number that decides its burn and its unit, what it needs, and its
// solver entry. Every writer, option and message that names a strategy reads this table, so
// adding a strategy means writing its solver and one row of kStrategies (src/case/strategy.cpp).

#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace apogee {

class CaseSolver;
struct SearchBounds;
struct StrategyOutcome;

//! The burn strategies; the numbers index kStrategies. kThrustCurve is the motor of
//! engine.thrust_curve, for cases that have one.
enum class Strategy : std::uint8_t { kConstantQ, kConstantMdot, kOptimal, kThrustCurve };
inline constexpr std::size_t kStrategyCount = 4;

//! What the one number of a one-parameter strategy is.
enum class DecisionKind : std::uint8_t {
  kNone,       //!< no one number decides the burn (the optimal program)
  kQ,          //!< q of the constant-q burn (m/s)
  kMassFlow,   //!< the constant mass flow (kg/s)
  kTimeScale,  //!< the time scale s of a motor's thrust curve T(t / s) / s (dimensionless)
};

//! One row of the registry.
struct StrategyInfo {
  Strategy strategy;
  const char* json_name;  //!< in outputs: objects, CSV rows, meta.solver keys
  const char* cli_name;   //!< --strategy spells it so (the JSON name is accepted too)
  const char* title;      //!< for people: tables, messages
  const char* help;       //!< what it is, in one clause, for --help
  DecisionKind decision;
  const char* decision_key;   //!< the decision's key with its unit ("q_m_s"); nullptr: none
  const char* decision_unit;  //!< for people ("m/s"; "" for the time scale); nullptr: none
  const char* unit_suffix;    //!< the search bounds' key suffix ("m_s"); nullptr: none
  bool needs_motor;           //!< only cases with engine.thrust_curve have it
  //! The name of a second row the strategy writes (the motor at its best time scale); nullptr:
  //! none.
  const char* best_row_name;
  //! Its apogee at the answer of `optimize`, by the solver of the case's model. @throw
  //! PhysicsError when the strategy fails on the case (then it fails alone).
  StrategyOutcome (CaseSolver::*solve)(const SearchBounds& bounds) const;
};

//! The registry, in output order.
extern const std::array<StrategyInfo, kStrategyCount> kStrategies;

//! The row of a strategy.
const StrategyInfo& info(Strategy s);
//! Its JSON name (info(s).json_name).
const char* strategy_id(Strategy s);
//! The strategy named `name`: its CLI or JSON name, any case ("constant-q", "Constant_Q").
std::optional<Strategy> strategy_named(std::string_view name);
//! "constant-q, constant-mdot, optimal and thrust-curve": the CLI names of `strategies`.
std::string cli_names(const std::vector<Strategy>& strategies, const char* last_joint = "and");
//! Every strategy, in registry order.
std::vector<Strategy> all_strategies();

//! A set of strategies (a run's --strategy), iterated in registry order.
class StrategySet {
 public:
  //! Every strategy (those that need a motor only where the case has one).
  static StrategySet all() { return StrategySet(~0ULL); }
  //! Only `strategies`; empty: all().
  static StrategySet of(const std::vector<Strategy>& strategies);
  bool has(Strategy s) const { return bits_.test(index(s)); }
  void add(Strategy s) { bits_.set(index(s)); }
  void remove(Strategy s) { bits_.reset(index(s)); }
  bool empty() const { return bits_.none(); }
  std::vector<Strategy> list() const;

 private:
  explicit StrategySet(unsigned long long bits) : bits_(bits) {}
  static std::size_t index(Strategy s) { return static_cast<std::size_t>(s); }
  std::bitset<kStrategyCount> bits_;
};

}  // namespace apogee

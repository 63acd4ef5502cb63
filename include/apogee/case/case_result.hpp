#pragma once
// What the case solvers answer: each strategy's result in its own type (a one-parameter optimum,
// the optimal program with the method that found it, a motor), its status, and the case's
// results indexed by strategy; the time series of a simulated flight and the apogee curve.

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "apogee/case/flight_limits.hpp"
#include "apogee/case/general_optimum.hpp"
#include "apogee/case/strategy.hpp"
#include "apogee/paper/goddard.hpp"
#include "apogee/paper/goddard_max_q.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/motor_flight.hpp"

namespace apogee {

//! A bounded one-dimensional search with its bounds (q in m/s or mass flow in kg/s).
struct SearchSummary {
  ScalarOptimum result;
  double lo = 0, hi = 0;
};

//! The second, independent method of the paper for constant q: the root of the corrected
//! dh/dq = 0 (Eq. 19), and the same burn integrated by the implicit scheme (Eq. 17).
struct ConstantQChecks {
  ScalarRoot root;                            //!< over q (m/s)
  std::optional<Trajectory> root_trajectory;  //!< at root.x, when found
  Trajectory implicit;                        //!< implicit scheme at the searched q
  ErrorEstimate implicit_error;               //!< Richardson, N vs N/2
};

//! The paper's approximate constant-flow model (Eqs. 10-13) at its own optimum (Eq. 19).
struct ApproximateFlowCheck {
  std::optional<std::string> unavailable;  //!< why, when the model does not apply to the case
  ScalarRoot root;                         //!< over v_r (m/s)
  double mass_flow_kg_s = 0;               //!< Eq. 13 at the root
  Trajectory trajectory;                   //!< approximate model at its optimum
  Trajectory flown;                        //!< the real trajectory flown at mass_flow_kg_s
};

//! One of the simple strategies at its optimum. The checks exist for the paper's model only;
//! empty means "not applicable" to the case's model.
struct StrategyOptimum {
  double decision = 0;  //!< q (m/s) or the mass flow (kg/s) at the optimum
  Trajectory trajectory;
  double apogee_error_estimate_m = 0;
  std::optional<double> apogee_extrapolated_m;  //!< Richardson-extrapolated apogee, when known
  //! Of a constant mass flow at the optimum: mdot c(0) / (m_o g(0)).
  std::optional<double> thrust_to_weight_at_launch;
  SearchSummary search;
  std::optional<ConstantQChecks> constant_q_checks;
  std::optional<ApproximateFlowCheck> approximate;
  FlightLoads loads;                 //!< of the flight at `decision`
  std::optional<PlaneFlight> plane;  //!< a flight in the launch plane: its own answers
  //! With limits in the spec: the unconstrained optimum and the limit that binds (then
  //! decision and trajectory are the limited optimum's, flown by the adaptive integrator; the
  //! search, the checks and the approximate model are the unconstrained problem's).
  std::optional<LimitedOptimum> limited;
  std::vector<std::string> broken_limits;  //!< the spec's limits the flight at `decision` breaks
  //! True when no burn of the family keeps within the limits (limited->infeasible says why).
  bool infeasible() const { return limited && !limited->infeasible.empty(); }
};

//! How the optimal program was found: the method's own solution type, with its checks and
//! bookkeeping. The paper's model: in closed form (GoddardResult), or under a max-q limit
//! (GoddardMaxQ); other models: from the necessary conditions, by shooting on the switching
//! times of the direct method's structure, or by the direct method.
using OptimalSolution = std::variant<GoddardResult, GoddardMaxQ, GeneralIndirectOptimum,
                                     GeneralShootingOptimum, GeneralDirectOptimum>;

//! The optimal program over all burns (the Goddard problem, docs/theory/goddard.md).
struct OptimalProgram {
  explicit OptimalProgram(OptimalSolution s) : solution(std::move(s)) {}
  OptimalSolution solution;  //!< the method that gives the result
  //! The direct method run beside another method as its check (solver.optimal_method "both",
  //! across Cd(Mach) kinks, or as the start of the shooting).
  std::optional<GeneralDirectOptimum> direct_check;
  Trajectory trajectory;                          //!< of `solution`
  std::optional<double> apogee_error_estimate_m;  //!< known for the numerical methods
  //! Why a numerical method other than the indirect one gives the result, when the indirect
  //! solve failed or its conditions did not hold.
  std::optional<std::string> fallback_reason;
  double dry_mass_kg = 0;  //!< m_r, for the arc's propellant
  FlightLoads loads;       //!< of its flight (an impulse: unbounded thrust)
  //! The spec's limits it breaks (the structures hold max-q on their boundary arcs, the direct
  //! method carries max-q and acceleration limits as path constraints: none should be broken).
  std::vector<std::string> broken_limits;
  //! The limits its flight reaches (reached_limits): those it flies on.
  std::vector<std::string> active_limits;
  //! True when the spec's path limits do not bind: this is the unconstrained program, solved
  //! without them, which keeps them with margin (src/case/slack_limits.hpp).
  bool solved_without_path_limits = false;

  //! The solution when `solution` holds a T, else nullptr.
  template <class T>
  const T* as() const {
    return std::get_if<T>(&solution);
  }
  //! The direct method's run, whether it gives the result or checks it; nullptr if it did not run.
  const GeneralDirectOptimum* direct() const {
    const auto* d = as<GeneralDirectOptimum>();
    return d ? d : (direct_check ? &*direct_check : nullptr);
  }
};

//! The method's name in outputs: "semi_analytic", "semi_analytic_max_q", "indirect", "shooting"
//! or "direct".
const char* method_id(const OptimalSolution& s);

//! The motor of engine.thrust_curve flown as it is (time scale 1) and at its best time scale s
//! (the thrust curve T(t / s) / s: the same impulse and shape, burnt s times slower).
struct MotorResult {
  explicit MotorResult(Motor m) : motor(std::move(m)) {}
  Motor motor;
  MotorFlight as_is;                         //!< s = 1
  double apogee_error_estimate_m = 0;        //!< the apogee minus that of a run at tolerances / 100
  SearchSummary search;                      //!< over s, bounded by lift-off (motor_max_time_scale)
  double best_unconstrained_time_scale = 0;  //!< search.result.x
  //! The best time scale: search.result.x, or the one nearest to it within the spec's limits.
  double best_time_scale = 0;
  MotorFlight best;  //!< at best_time_scale
  FlightLoads as_is_loads, best_loads;
  std::vector<std::string> as_is_broken_limits;  //!< the limits the motor as it is breaks
  std::vector<std::string> best_broken_limits;   //!< and at its best time scale
  std::string best_active_limit;  //!< the limit that binds the best time scale; empty: none
  std::string best_infeasible;    //!< why no time scale keeps within the limits; empty: one does
};

//! How a strategy ended: with its answer, with no burn within the spec's limits (an answer
//! too: the unconstrained optimum and the limit it breaks), or failed with the reason.
enum class StrategyStatus : std::uint8_t { kOk, kInfeasible, kFailed };
//! "ok", "infeasible", "failed".
const char* to_string(StrategyStatus s);

//! One strategy of one case: its result, or why it failed.
struct StrategyOutcome {
  Strategy strategy = Strategy::kConstantQ;
  //! The failure's message, or the result of the strategy's type.
  std::variant<std::string, StrategyOptimum, OptimalProgram, MotorResult> value;

  StrategyStatus status() const;
  //! The failure's message or, when infeasible, why; empty when ok.
  std::string error() const;
  template <class T>
  const T* as() const {
    return std::get_if<T>(&value);
  }
  //! The apogee the strategy answers with (the optimum; the motor as it is); NaN when failed.
  double apogee_m() const;
};

//! The strategies of one case, indexed by strategy (those not selected empty).
struct CaseResult {
  std::array<std::optional<StrategyOutcome>, kStrategyCount> outcomes;
  std::vector<std::string> models;  //!< the case's models in words; empty: the paper's
  //! The launch site's altitude above sea level (m): every altitude of the results is above
  //! the site.
  double launch_altitude_m = 0;

  const StrategyOutcome* operator[](Strategy s) const {
    const auto& o = outcomes[static_cast<std::size_t>(s)];
    return o ? &*o : nullptr;
  }
  //! The result of strategy s when it has one of type T, else nullptr.
  template <class T>
  const T* get(Strategy s) const {
    const StrategyOutcome* o = (*this)[s];
    return o ? o->as<T>() : nullptr;
  }
  const StrategyOptimum* constant_q() const { return get<StrategyOptimum>(Strategy::kConstantQ); }
  const StrategyOptimum* constant_mdot() const {
    return get<StrategyOptimum>(Strategy::kConstantMdot);
  }
  const OptimalProgram* optimal() const { return get<OptimalProgram>(Strategy::kOptimal); }
  const MotorResult* thrust_curve() const { return get<MotorResult>(Strategy::kThrustCurve); }
  //! The strategies computed, in registry order.
  std::vector<const StrategyOutcome*> computed() const;
  //! How many of them failed.
  std::size_t failed() const;
};

//! A time series of one flight, the same columns for every strategy and model
//! (docs/reference/outputs.md, "simulate"). Extras are model-specific solutions beside the common
//! ones (NaN: no value).
struct TimeSeries {
  std::vector<std::string> phase;
  std::vector<double> t_s, mass_kg, mass_flow_kg_s, thrust_N, v_m_s, h_m;
  //! Derived from the state by the flight model: sensed axial acceleration (T - D) / m, Mach
  //! number (NaN when the air's speed of sound is unknown), 1/2 rho v^2 and the drag force.
  std::vector<double> a_m_s2, mach, dynamic_pressure_Pa, drag_N;
  struct Extra {
    std::string name;  //!< column name with its unit
    std::vector<double> values;
  };
  std::vector<Extra> extras;
  //! Where the loads may have kinks besides the phases (loads_of): the model's, set by
  //! fill_derived_columns, and the rows of a tabulated thrust or flow, set by its flight.
  LoadKinks kinks;
  std::size_t size() const { return t_s.size(); }
  //! Room for n rows in the state columns.
  void reserve(std::size_t n);
  //! Appends a row of the state columns (the derived ones are filled in by the solver).
  void push(const char* phase_name, double t, double m, double mdot, double thrust, double v,
            double h);
};

//! One simulated flight.
struct Simulation {
  std::optional<double> q_m_s, mass_flow_kg_s, time_scale;  //!< the decision flown
  //! Burn and coast summaries, one per solution (the series' own first), by solution name.
  std::vector<std::pair<std::string, Trajectory>> summaries;
  std::optional<OptimalProgram> optimal;  //!< Strategy::kOptimal only
  TimeSeries series;
  std::vector<std::string> models;  //!< the case's models in words; empty: the paper's
};

//! One point of the apogee against the offset phi from the optimum (Eqs. 30-31).
struct CurvePoint {
  double phi_percent = 0;
  //! Absent where no burn of the family reaches the point (e.g. below the lift-off flow).
  std::optional<double> decision, burnout_velocity_m_s, apogee_m;
  std::optional<double> approximate_apogee_m;  //!< constant flow, paper's model only
};
struct Curve {
  double optimum = 0;  //!< q_opt (m/s, Eq. 30) or v_r,opt (m/s, Eq. 31)
  std::vector<CurvePoint> points;
};

}  // namespace apogee

#pragma once
// One case, every model: the pipeline from a validated case to its results. make_case_solver()
// is the only place that chooses between the paper's solvers (closed forms, implicit scheme,
// Eq. 19 roots, the semi-analytic Goddard optimum) and the general ones (the adaptive
// integrator and the direct method); everything above it (the writers of report.hpp, the CLI)
// sees one result type per question and never asks which model a case uses.

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apogee/case/case_spec.hpp"
#include "apogee/case/flight_limits.hpp"
#include "apogee/case/general_optimum.hpp"
#include "apogee/paper/goddard.hpp"
#include "apogee/paper/goddard_max_q.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/motor_flight.hpp"

namespace apogee {

//! What the output says instead of the paper's closed-form, approximate and implicit solutions
//! and the Eq. 19 roots for a model other than the paper's.
inline constexpr const char* kNotApplicable =
    "not applicable: the paper's closed-form, approximate and implicit solvers and the Eq. 19 "
    "roots assume constant air, gravity, jet velocity and Cd";

//! The burn strategies; kThrustCurve is the motor of engine.thrust_curve (README "Real
//! motors"), for cases that have one.
enum class Strategy { kConstantQ, kConstantMdot, kOptimal, kThrustCurve };
//! Identifier in outputs: "constant_q", "constant_mdot", "optimal", "thrust_curve".
const char* strategy_id(Strategy s);

//! Which strategies a run computes (apogee optimize --strategy); default all (the motor's for
//! cases with a motor).
struct StrategySelection {
  bool constant_q = true, constant_mdot = true, optimal = true, thrust_curve = true;
  //! The flag of a strategy.
  bool& flag(Strategy s) {
    switch (s) {
      case Strategy::kConstantQ:
        return constant_q;
      case Strategy::kConstantMdot:
        return constant_mdot;
      case Strategy::kOptimal:
        return optimal;
      case Strategy::kThrustCurve:
        break;
    }
    return thrust_curve;
  }
  bool has(Strategy s) const { return StrategySelection(*this).flag(s); }
  //! Only `strategies`; empty: all of them.
  static StrategySelection of(const std::vector<Strategy>& strategies) {
    if (strategies.empty())
      return {};
    StrategySelection out{false, false, false, false};
    for (Strategy s : strategies)
      out.flag(s) = true;
    return out;
  }
};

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
  SearchSummary search;
  std::optional<ConstantQChecks> constant_q_checks;
  std::optional<ApproximateFlowCheck> approximate;
  FlightLoads loads;  //!< of the flight at `decision`
  //! With limits in the spec: the unconstrained optimum and the limit that binds (then
  //! decision and trajectory are the limited optimum's, flown by the adaptive integrator; the
  //! search, the checks and the approximate model are the unconstrained problem's).
  std::optional<LimitedOptimum> limited;
};

//! The optimal program over all burns (the Goddard problem, docs/goddard.md).
struct OptimalProgram {
  Trajectory trajectory;                          //!< of the method that gives the result
  std::optional<double> apogee_error_estimate_m;  //!< known for the indirect and direct methods
  std::optional<GoddardResult> semi_analytic;     //!< the paper's model
  //! The paper's model under a dynamic-pressure limit (docs/limits.md §3), when it binds.
  std::optional<GoddardMaxQ> semi_analytic_max_q;
  std::optional<GeneralIndirectOptimum> indirect;  //!< from the necessary conditions
  std::optional<GeneralDirectOptimum> direct;      //!< the direct method (result or check)
  //! Shooting on the switching times of the direct method's structure, where the direct
  //! method would give the result (the indirect solve failed or its conditions did not hold).
  std::optional<GeneralShootingOptimum> shooting;
  //! Which of them gives the result: "semi_analytic", "semi_analytic_max_q", "indirect",
  //! "shooting" or "direct".
  std::string method;
  //! Why the direct method gives the result instead of the indirect one, when it does because
  //! the indirect solve failed or its conditions did not hold.
  std::optional<std::string> fallback_reason;
  double dry_mass_kg = 0;  //!< m_r, for the arc's propellant
  FlightLoads loads;       //!< of its flight (an impulse: unbounded thrust)
  //! The spec's limits it breaks (the structures hold max-q on their boundary arcs, the direct
  //! method carries max-q and acceleration limits as path constraints: none should be broken).
  std::vector<std::string> broken_limits;
};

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
  std::string best_active_limit;  //!< the limit that binds the best time scale; empty: none
  std::string best_infeasible;    //!< why no time scale keeps within the limits; empty: one does
};

//! The strategies of one case at their optimum (those selected; the others empty).
struct CaseResult {
  std::optional<StrategyOptimum> constant_q, constant_mdot;
  std::optional<OptimalProgram> optimal;
  std::optional<MotorResult> thrust_curve;  //!< cases with a motor
  double thrust_to_weight_at_launch = 0;    //!< of the optimal constant mass flow, when computed
  std::vector<std::string> models;          //!< the case's models in words; empty: the paper's
};

//! A time series of one flight, the same columns for every strategy and model (README
//! "simulate"). Extras are model-specific solutions beside the common ones (NaN: no value).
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

//! What the output's meta states about the solvers of a spec (model names do not sweep, so it
//! holds for every case).
struct SolverDescription {
  std::vector<std::pair<std::string, std::string>> methods;  //!< meta.solver
  std::vector<std::string> assumptions;                      //!< meta.assumptions
  //! Lines for atmosphere, gravity, thrust, drag coefficient; empty for the paper's model.
  std::vector<std::string> models;
};

//! The solvers of one case.
class CaseSolver {
 public:
  virtual ~CaseSolver() = default;
  //! The selected strategies at their optimum (the simple ones and the optimal program).
  //! @throw PhysicsError when the physics fails.
  virtual CaseResult optimize(const SearchBounds& bounds,
                              const StrategySelection& selection) const = 0;
  //! The flight of `strategy` at `decision` (q, mass flow or the motor's time scale; empty:
  //! the optimum, or the motor as it is), with the
  //! coast sampled at `coast_points` times where the solution is in closed form.
  virtual Simulation simulate(Strategy strategy, std::optional<double> decision,
                              int coast_points) const = 0;
  //! The flight of a one-parameter strategy at `decision` (q, mass flow or the motor's time
  //! scale) as optimize reports a strategy at its optimum (the paper's closed form for
  //! constant q, the implicit scheme for constant flow, the adaptive integrator in every other
  //! model), with its loads. @throw UsageError for Strategy::kOptimal (no one-parameter burn);
  //! PhysicsError when the flight fails (e.g. no lift-off).
  virtual FamilyFlight fly(Strategy strategy, double decision) const = 0;
  //! Apogee against phi (percent) for a simple strategy. @throw UsageError for phi <= -100.
  virtual Curve curve(Strategy strategy, const std::vector<double>& phis) const = 0;
  virtual SolverDescription describe() const = 0;
};

//! The solver for a case: the paper's when every model is the paper's, the general one else.
std::unique_ptr<CaseSolver> make_case_solver(const CaseSpec& spec);

//! The optimum of one case: make_case_solver(spec)->optimize(bounds, selection).
CaseResult solve_case(const CaseSpec& spec, const SearchBounds& bounds = {},
                      const StrategySelection& selection = {});

//! Fills a series' derived columns (acceleration, Mach, dynamic pressure, drag) from its state
//! columns through the flight model.
void fill_derived_columns(const FlightModel& model, TimeSeries& series);
//! The derived columns at one state (fill_derived_columns row by row): the sensed acceleration
//! (g on the pad), the Mach number (NaN without a speed of sound), 1/2 rho v^2 and the drag.
struct DerivedColumns {
  double a_m_s2, mach, dynamic_pressure_Pa, drag_N;
};
DerivedColumns derived_columns(const FlightModel& model, bool on_pad, double mass_kg,
                               double thrust_N, double v_m_s, double h_m);
//! The same in flight, in the air `air` with its drag constant (kg/m) already looked up (the
//! paper's air and Cd are the same along the whole flight). Inline: the paper's loads call it
//! at every node of the implicit scheme.
inline DerivedColumns derived_columns(const AirState& air, double drag_constant_kg_m,
                                      double mass_kg, double thrust_N, double v_m_s) {
  const double v = v_m_s;
  DerivedColumns d{};
  d.drag_N = drag_constant_kg_m * v * std::abs(v);  // Eq. 1b
  d.dynamic_pressure_Pa = 0.5 * air.density_kg_m3 * v * v;
  d.mach = std::isfinite(air.speed_of_sound_m_s) && air.speed_of_sound_m_s > 0.0
               ? std::abs(v) / air.speed_of_sound_m_s
               : std::numeric_limits<double>::quiet_NaN();
  d.a_m_s2 = (thrust_N - d.drag_N) / mass_kg;  // what an accelerometer reads in flight
  return d;
}

//! The series of flight samples (derived columns filled in).
TimeSeries series_of(const FlightModel& model, const std::vector<FlightSample>& samples);

//! A simple strategy's burn at x flown by the adaptive integrator, with its loads.
FamilyFlight fly_family(const FlightModel& model, BurnProgram program, double x,
                        const AdaptiveSettings& settings);

//! Fills s.loads and, when the spec has limits, s.limited, and moves s.decision and
//! s.trajectory to the optimum within them (the search's lower bound is the mildest burn).
void apply_limits(StrategyOptimum& s, const FlightModel& model, BurnProgram program,
                  const CaseSpec& spec);

//! Fills the optimal program's loads and broken limits from its series.
void attach_optimal_loads(OptimalProgram& o, const TimeSeries& series, const CaseSpec& spec);

//! The message of the exception being handled when it fails only its case (the physics or the
//! numerics: PhysicsError or any other std::exception); SpecError, UsageError and bad_alloc,
//! which end the whole run, are rethrown.
std::string case_failure_message();

//! Rethrows the exception being handled with "case I: " in front of its message: PhysicsError
//! and any other std::exception as PhysicsError (exit 3); SpecError, UsageError and bad_alloc
//! unchanged.
[[noreturn]] void rethrow_for_case(std::size_t index);

}  // namespace apogee

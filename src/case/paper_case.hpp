#pragma once
// The case solvers behind make_case_solver() (include/apogee/case/case_solver.hpp); internal.

#include <functional>

#include "apogee/case/case_solver.hpp"
#include "apogee/models/flight_model.hpp"
#include "apogee/models/paper_model.hpp"

namespace apogee {

//! The paper's model: closed forms, implicit scheme, Eq. 19 roots, semi-analytic Goddard.
class PaperCaseSolver final : public CaseSolver {
 public:
  //! @throw PhysicsError unless the derived model is finite (check_model).
  explicit PaperCaseSolver(const CaseSpec& spec);
  StrategyOutcome constant_q(const SearchBounds& bounds) const override;
  StrategyOutcome constant_mdot(const SearchBounds& bounds) const override;
  StrategyOutcome optimal(const SearchBounds& bounds) const override;
  Simulation simulate(Strategy strategy, std::optional<double> decision,
                      int coast_points) const override;
  FamilyFlight fly(Strategy strategy, double decision) const override;
  Curve curve(Strategy strategy, const std::vector<double>& phis) const override;
  SolverDescription describe() const override;

 private:
  OptimalProgram optimal_program() const;
  Simulation simulate_burn(Strategy strategy, std::optional<double> decision,
                           int coast_points) const;
  Simulation simulate_optimal(int coast_points) const;
  Simulation optimal_simulation(OptimalProgram o, int coast_points, int phase_points) const;
  template <class Program>
  FlightLoads implicit_loads(const Program& program, const FlightModel& flight) const;
  FlightLoads implicit_loads(const ImplicitSeries& nodes, const FlightModel& flight) const;

  PaperModel model_;
};

//! Every other model: the adaptive integrator and the direct method on the flight model.
class GeneralCaseSolver final : public CaseSolver {
 public:
  explicit GeneralCaseSolver(const CaseSpec& spec);
  StrategyOutcome constant_q(const SearchBounds& bounds) const override;
  StrategyOutcome constant_mdot(const SearchBounds& bounds) const override;
  StrategyOutcome optimal(const SearchBounds& bounds) const override;
  Simulation simulate(Strategy strategy, std::optional<double> decision,
                      int coast_points) const override;
  FamilyFlight fly(Strategy strategy, double decision) const override;
  Curve curve(Strategy strategy, const std::vector<double>& phis) const override;
  SolverDescription describe() const override;
  std::vector<std::string> models() const override { return model_.description(); }

 private:
  OptimalProgram optimal_program() const;
  StrategyOptimum simple_optimum(BurnProgram program, const SearchBounds& bounds) const;

  FlightModel model_;
};

//! What a flight's method says of itself in meta.assumptions, around the lines of the models.
struct FlightWords {
  const char* motion;      //!< the first line: the equation of motion flown
  const char* constant_q;  //!< how constant q is a throttle law in this flight
  const char* integrator;  //!< how the trajectories are integrated and their events found
  const char* last;        //!< what does not apply and what is left out
};
//! The vertical flight's words (the adaptive integrator on the one equation of motion).
extern const FlightWords kVerticalFlightWords;
//! The assumptions of a case's models (meta.assumptions): only of the models it uses, between
//! the flight's own words.
std::vector<std::string> general_model_assumptions(const FlightModel& model, const CaseSpec& spec,
                                                   const FlightWords& words = kVerticalFlightWords);
//! A strategy's optimum as optimize_general found it.
StrategyOptimum from_general(const GeneralStrategyOptimum& g);

//! A flight in the launch plane (docs/theory/plane.md): the motor, constant flow and constant q
//! flown by fly_plane; the optimal program is not flown in the plane (it fails with the reason).
class PlaneCaseSolver final : public CaseSolver {
 public:
  explicit PlaneCaseSolver(const CaseSpec& spec);
  StrategyOutcome constant_q(const SearchBounds& bounds) const override;
  StrategyOutcome constant_mdot(const SearchBounds& bounds) const override;
  StrategyOutcome optimal(const SearchBounds& bounds) const override;
  StrategyOutcome thrust_curve(const SearchBounds& bounds) const override;
  Simulation simulate(Strategy strategy, std::optional<double> decision,
                      int coast_points) const override;
  FamilyFlight fly(Strategy strategy, double decision) const override;
  Curve curve(Strategy strategy, const std::vector<double>& phis) const override;
  SolverDescription describe() const override;
  std::vector<std::string> models() const override;

 private:
  PlaneBurn burn_of(Strategy strategy, double decision) const;
  FamilyFlight fly_burn(const PlaneBurn& burn, const AdaptiveSettings& settings,
                        TimeSeries* series = nullptr) const;
  //! The trajectory of `strategy`'s burn at x, as its searches and curve fly it.
  FamilyTrajectory family_trajectory(Strategy strategy) const;
  StrategyOptimum family_optimum(Strategy strategy, const SearchBounds& bounds) const;
  PlaneModel model_;
};

//! The optimal program of a flight model by the numerical methods: the indirect one (the
//! necessary conditions, the arcs of the max-q and acceleration limits included) unless
//! solver.optimal_method is "direct"; the direct method where the indirect solve fails or its
//! conditions do not hold (fallback_reason says why), or as the check ("both").
//! @throw LiftoffError, PhysicsError as solve_direct.
OptimalProgram numerical_optimal_program(const FlightModel& model, const CaseSpec& spec);

//! meta.solver.optimal for a method: `exact` (the indirect method's text), the direct method's,
//! or both.
std::string optimal_method_text(OptimalMethod method, const std::string& exact);

//! The series and summary of a general (indirect or direct) optimal program into `sim`.
void optimal_series(const OptimalProgram& o, const FlightModel& model, const CaseSpec& spec,
                    Simulation& sim);

//! Coast samples of the closed-form coast when the loads are taken from a series (the coast's
//! loads fall from burnout on, so its samples only need to exist).
inline constexpr int kLoadsCoastPoints = 2;
//! Samples per burn phase of the semi-analytic optimal program for its loads: the peaks of the
//! singular arc are at its ends or smooth between (the cubics through 21 samples leave
//! ~1e-6 relative), where simulate prints 101.
inline constexpr int kLoadsPointsPerPhase = 21;

//! Search bounds of the motor's time scale s (the upper one lowered to where the motor still
//! lifts the rocket off, motor_max_time_scale).
inline constexpr double kMotorTimeScaleLower = 0.01;
inline constexpr double kMotorTimeScaleUpper = 100.0;

//! The motor of a case as it is and at its best time scale. @throw PhysicsError without a motor,
//! LiftoffError when it cannot lift the rocket off as it is, PhysicsError as fly_motor.
MotorResult optimize_motor(const CaseSpec& spec);
//! A flight of the case's motor at time scale s and the settings, with its loads into `loads`
//! when given: the vertical one (vertical_motor_flyer) or the plane's.
using MotorFlyer =
    std::function<MotorFlight(double s, const AdaptiveSettings& settings, FlightLoads* loads)>;
MotorFlyer vertical_motor_flyer(const CaseSpec& spec);
//! optimize_motor with the flights of `fly`.
MotorResult optimize_motor(const CaseSpec& spec, const MotorFlyer& fly);
//! The motor at time scale s on the case's flight model, with its loads. @throw as
//! optimize_motor.
FamilyFlight fly_motor_case(const CaseSpec& spec, double time_scale);
//! The UsageError of CaseSolver::fly for a strategy with no one parameter.
[[noreturn]] void throw_not_one_parameter(Strategy strategy);

//! The flight of the case's motor at `time_scale` (empty: 1, the motor as it is), with the
//! phases pad, burn and coast. @throw as optimize_motor.
Simulation simulate_motor(const CaseSpec& spec, std::optional<double> time_scale);

//! What meta.solver.thrust_curve says of the motor strategy.
inline constexpr const char* kMotorMethodText =
    "the motor's thrust curve, linear between its rows, mass flow T / c with c = total impulse / "
    "propellant mass; held on the pad until the thrust exceeds the weight; Boost.Odeint "
    "runge_kutta_dopri5 between the rows at solver.rtol and solver.atol_m, then the coast; best "
    "time scale s of T(t / s) / s by NLopt LN_BOBYQA on ln(s)";

//! @throw PhysicsError unless every constant of the model is finite and m_o > m_r, v_j > 0
//! (extreme but legal specs can overflow, e.g. a diameter of 1e200 m).
void check_model(const PaperModel& model);

//! The burn program of a one-parameter strategy: constant q, else constant mass flow.
BurnProgram family_program(Strategy strategy);

//! q at the offset phi (percent) from q_opt (Eq. 30). @throw UsageError unless q > 0.
double decision_at_phi(double optimum, double phi_percent);

//! Apogee against phi (percent) of a one-parameter family on the flights of `fly`, from its
//! optimum `best`: constant q at (1 + phi) q_opt (Eq. 30), constant flow at the flow whose
//! burnout velocity is (1 + phi) v_r,opt (Eq. 31, on the branch through the optimum). A point no
//! flight reaches is left empty. @throw UsageError for phi <= -100 (constant q).
Curve family_curve(BurnProgram program, const GeneralStrategyOptimum& best,
                   const FamilyTrajectory& fly, const AdaptiveSettings& settings,
                   const std::vector<double>& phis);

//! The root of f in [lo, hi] by TOMS 748, or nothing when f(lo) < 0 < f(hi) does not hold.
std::optional<double> bracketed_root(const std::function<double(double)>& f, double lo, double hi);

}  // namespace apogee

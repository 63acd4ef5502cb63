#pragma once
// One case, every model: the pipeline from a validated case to its results. make_case_solver()
// is the only place that chooses between the paper's solvers (closed forms, implicit scheme,
// Eq. 19 roots, the semi-analytic Goddard optimum) and the general ones (the adaptive
// integrator and the direct method); everything above it (the writers of report.hpp, the CLI)
// sees one result type per question and never asks which model a case uses.

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apogee/case/case_result.hpp"
#include "apogee/case/case_spec.hpp"
#include "apogee/case/flight_limits.hpp"
#include "apogee/case/strategy.hpp"

namespace apogee {

//! What the output says instead of the paper's closed-form, approximate and implicit solutions
//! and the Eq. 19 roots for a model other than the paper's.
inline constexpr const char* kNotApplicable =
    "not applicable: the paper's closed-form, approximate and implicit solvers and the Eq. 19 "
    "roots assume constant air, gravity, jet velocity and Cd";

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
  explicit CaseSolver(const CaseSpec& spec) : spec_(spec) {}
  virtual ~CaseSolver() = default;
  CaseSolver(const CaseSolver&) = delete;
  CaseSolver& operator=(const CaseSolver&) = delete;

  //! The strategies of `selection` at their optimum, each by its registry entry (those that
  //! need a motor only where the case has one). A strategy whose physics fails is recorded in
  //! its place, failed with the reason, and the others are computed as usual; with `fail_fast`
  //! its exception propagates instead. SpecError, UsageError and bad_alloc always propagate.
  CaseResult optimize(const SearchBounds& bounds, const StrategySet& selection,
                      bool fail_fast = false) const;

  //! The registry's solver entries (kStrategies[i].solve): one strategy at its optimum.
  //! @throw PhysicsError when its physics fails.
  virtual StrategyOutcome constant_q(const SearchBounds& bounds) const = 0;
  virtual StrategyOutcome constant_mdot(const SearchBounds& bounds) const = 0;
  virtual StrategyOutcome optimal(const SearchBounds& bounds) const = 0;
  //! The motor as it is and at its best time scale (the same for every model).
  virtual StrategyOutcome thrust_curve(const SearchBounds& bounds) const;
  //! The decision of constant q or constant mass flow (q, the mass flow) at the optimum that
  //! `optimize` reports for it, the spec's limits kept: what `simulate` flies when not given
  //! one. @throw PhysicsError with the strategy's failure, or why no burn of it keeps within
  //! the limits.
  double optimum_decision(Strategy strategy) const;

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
  //! The case's models in words (CaseResult::models); empty for the paper's.
  virtual std::vector<std::string> models() const { return {}; }

 protected:
  CaseSpec spec_;
};

//! The solver for a case: the paper's when every model is the paper's, the general one else.
std::unique_ptr<CaseSolver> make_case_solver(const CaseSpec& spec);

//! The optimum of one case: make_case_solver(spec)->optimize(bounds, selection, fail_fast).
CaseResult solve_case(const CaseSpec& spec, const SearchBounds& bounds = {},
                      const StrategySet& selection = StrategySet::all(), bool fail_fast = false);

//! Fills a series' derived columns (acceleration, Mach, dynamic pressure, drag) from its state
//! columns through the flight model, and its kinks' Mach numbers and altitudes (load_kinks).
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

//! Fills s.loads (and s.plane, for a flight in the launch plane) and, when the spec has limits,
//! s.limited, and moves s.decision and s.trajectory to the optimum within them (the search's lower
//! bound is the mildest burn).
void apply_limits(StrategyOptimum& s, const FlightModel& model, BurnProgram program,
                  const CaseSpec& spec);
//! A one-parameter burn at x flown at the settings, with its loads.
using FamilyFlyer = std::function<FamilyFlight(double x, const AdaptiveSettings& settings)>;
//! apply_limits with the flights of `fly` (the flight in the launch plane's).
void apply_limits(StrategyOptimum& s, const FamilyFlyer& fly, BurnProgram program,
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

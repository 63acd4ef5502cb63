#pragma once
// The optimum burn of a case under any flight model (docs/reference/models.md): constant
// mass flow (search over the flow) and constant q as a throttle law (search over q), each by
// NLopt's bounded search on the apogee of the adaptive integrator. The paper's closed-form,
// approximate and implicit solvers and the Eq. 19 roots do not apply to these models. The
// optimal program (the Goddard problem) is found from the necessary conditions
// (indirect_optimal.hpp) or by the direct method of direct_optimal.hpp, on the model's dynamics.

#include <cstddef>
#include <functional>
#include <optional>

#include "apogee/case/case_spec.hpp"
#include "apogee/core/scalar_search.hpp"
#include "apogee/models/flight_model.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/adaptive_flight.hpp"
#include "apogee/solvers/direct_optimal.hpp"
#include "apogee/solvers/indirect_optimal.hpp"
#include "apogee/solvers/switching_shooting.hpp"

namespace apogee {

//! One strategy at its optimum under a general model.
struct GeneralStrategyOptimum {
  double lo = 0, hi = 0;               //!< search bounds (q in m/s, or mass flow in kg/s)
  ScalarOptimum search;                //!< NLopt over the parameter, objective: adaptive apogee
  Trajectory trajectory;               //!< at search.x
  double apogee_error_estimate_m = 0;  //!< apogee at (rtol, atol) minus at (rtol, atol) / 100
};

//! The optimal program (Goddard problem) under a general model, by the direct method.
struct GeneralDirectOptimum {
  DirectSettings settings;              //!< N = settings.segments
  std::optional<double> max_thrust;     //!< thrust bound (N), CaseSpec::max_thrust_N; empty: none
  std::optional<double> max_mass_flow;  //!< the bound as a mass flow, max_thrust / c(0) (kg/s)
  DirectResult result;                  //!< result.flight.apogee_m is the optimum found
  //! Apogee minus that of the same program flown with twice the RK4 steps (burn and coast).
  double apogee_error_estimate_m = 0;
  //! The flight as a Trajectory (coast_altitude_m = apogee - burnout altitude).
  Trajectory trajectory() const;
};

//! The optimal program (Goddard problem) under a general model, from the necessary conditions.
struct GeneralIndirectOptimum {
  std::optional<double> max_thrust;     //!< thrust bound (N), CaseSpec::max_thrust_N; empty: none
  std::optional<double> max_mass_flow;  //!< the bound as a mass flow, max_thrust / c(0) (kg/s)
  IndirectResult result;                //!< result.flight.apogee_m is the optimum
  //! Apogee minus that of the same program (the same arc exit) at tolerances / 100.
  double apogee_error_estimate_m = 0;
  //! The flight as a Trajectory (coast_altitude_m = apogee - burnout altitude).
  Trajectory trajectory() const;
};

//! The optimal program of the structure the direct method found, by shooting on its switching
//! times (solve_shooting; docs/theory/goddard.md, "Shooting on the switching times").
struct GeneralShootingOptimum {
  ShootingResult result;  //!< result.program.flight.apogee_m is the optimum of the structure
  //! Where the start came from: "direct" (the direct method's segments) or "indirect" (the
  //! indirect program that failed its conditions).
  std::string start;
  //! Apogee minus that of the same structure and switching times at tolerances / 100.
  double apogee_error_estimate_m = 0;
  std::optional<double> max_thrust;     //!< thrust bound (N), CaseSpec::max_thrust_N; empty: none
  std::optional<double> max_mass_flow;  //!< the bound as a mass flow, max_thrust / c(0) (kg/s)
  Trajectory trajectory() const;
};

//! Shooting from the direct solution `direct` and, when given, from the indirect program
//! `failed` that did not meet its conditions: the higher of the converged solutions within the
//! max-q limit to kLimitSlack, or empty when none converged (e.g. a structure fly_structure
//! cannot fly: an unbounded arc across a Cd(Mach) kink).
std::optional<GeneralShootingOptimum> optimize_general_shooting(const FlightModel& model,
                                                                const CaseSpec& spec,
                                                                const GeneralDirectOptimum& direct,
                                                                const IndirectResult* failed);

//! The indirect solver's settings of a case: the integrator's tolerances solver.rtol and
//! solver.atol_m, the rest IndirectSettings' defaults.
IndirectSettings indirect_settings(const CaseSpec& spec);

//! Solves the Goddard problem of a case from the necessary conditions (solve_indirect), with
//! the checks of the conditions and the error estimate. @throw PhysicsError as solve_indirect.
GeneralIndirectOptimum optimize_general_indirect(const FlightModel& model, const CaseSpec& spec);

//! The most Cd(Mach) kinks the optimal program is solved across (held on or jumped across, each
//! a phase of the indirect method and an event of its every arc; docs/theory/goddard.md, "Cd(Mach)
//! tables"). A table with more (a fine table of a smooth curve: 100000 rows of a curve held 98083
//! kinks of ~1e-5 in slope and took more than five minutes a case, failing its conditions all the
//! same) is taken by the indirect method as the smooth curve it samples, its partials by
//! differences across the rows; the direct method, run beside it for every table with kinks,
//! checks it and gives the result where it flies higher.
inline constexpr std::size_t kMaxHeldKinks = 32;

//! The model's dynamics for the direct method: D(h, v) = K(h, v) v |v| with
//! K = Cd(|v| / a(h)) rho(h) S / 2, g(h), c(h) = thrust at the ambient pressure p_a(h); the
//! altitude is clamped to the atmosphere's range (as the adaptive integrator's trial stages);
//! the Cd(Mach) table's kinks when it has at most kMaxHeldKinks.
AscentDynamics flight_dynamics(const FlightModel& model);

//! The direct method's settings for general models (optimize_general_direct; the output's
//! meta.solver.optimal states them).
DirectSettings general_direct_settings();

//! Segments N of the direct method for general models (chosen so that a us1976 case of
//! configs/us1976.json takes under 2 s; RK4 steps and tolerances in optimize_general_direct).
inline constexpr int kGeneralDirectSegments = 12;

//! The direct problem of a case: its masses, its dynamics, and engine.max_thrust_to_weight as
//! the mass-flow bound max_thrust_N / c(0).
DirectProblem general_direct_problem(const FlightModel& model, const CaseSpec& spec);

//! Solves the Goddard problem of a case by solve_direct from `warm_start` (empty:
//! goddard_warm_start of the launch paper model). @throw PhysicsError as solve_direct.
GeneralDirectOptimum optimize_general_direct(const FlightModel& model, const CaseSpec& spec,
                                             const std::vector<DirectSegment>& warm_start = {});

//! Integrator settings of a case (solver.rtol, solver.atol_m).
AdaptiveSettings adaptive_settings(const CaseSpec& spec);
//! The settings of the error estimates: tolerances / 100 (rtol at least 1e-15).
AdaptiveSettings refined(const AdaptiveSettings& s);

//! maximize_bounded of a flight's apogee over a burn parameter: a parameter at which the rocket
//! cannot lift off (LiftoffError) or falls back during the burn (FallBackError) scores 0 m; any
//! other failure of the flight is rethrown (the first one, rather than NLopt's own error).
ScalarOptimum maximize_flight_apogee(const std::function<double(double)>& apogee_m, double lo,
                                     double hi, double x0, const SearchSettings& settings);

//! Default bounds for q: those of the paper's model frozen at launch (default_q_bounds).
std::pair<double, double> general_q_bounds(const FlightModel& model);
//! Default bounds of the mass flow for general models, in lift-off flows m_o g(0) / c(0).
inline constexpr double kGeneralMassFlowLower = 1.001;
inline constexpr double kGeneralMassFlowUpper = 1000.0;
//! Default bounds for the mass flow: kGeneralMassFlowLower to kGeneralMassFlowUpper lift-off
//! flows.
std::pair<double, double> general_mass_flow_bounds(const FlightModel& model);

//! @throw PhysicsError when the physics fails at the optimum.
GeneralStrategyOptimum optimize_general(const FlightModel& model, BurnProgram program,
                                        const CaseSpec& spec, const SearchBounds& bounds = {});

//! The flight of a one-parameter burn at x and the integrator's settings.
using FamilyTrajectory = std::function<Trajectory(double x, const AdaptiveSettings& settings)>;
//! optimize_general with the flights of `fly` (the flight in the launch plane's): the bounds and
//! the start of the search are the model's.
GeneralStrategyOptimum optimize_family(const FlightModel& model, BurnProgram program,
                                       const CaseSpec& spec, const SearchBounds& bounds,
                                       const FamilyTrajectory& fly);

}  // namespace apogee

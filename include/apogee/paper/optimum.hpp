#pragma once
// The optimum burn of one case (paper section 3): for each strategy, the burnout velocity
// that maximises the apogee, found by NLopt's bounded search and by the root of Eq. 19.

#include <optional>
#include <string>

#include "apogee/core/quadrature.hpp"
#include "apogee/core/scalar_search.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/paper/constant_flow.hpp"
#include "apogee/paper/implicit_scheme.hpp"

namespace apogee {

//! Numerical settings of the paper's solvers.
struct SolverSettings {
  int intervals = 100;        //!< steps of the implicit scheme, Eq. 17 (the paper's 100)
  FlowCorrection correction;  //!< phi_r and C_a of Eq. 11b
  SearchSettings search;
};

//! Optional bounds on the decision variables, overriding the derived ones.
struct SearchBounds {
  std::optional<double> q_lo, q_hi;                  //!< m/s
  std::optional<double> mass_flow_lo, mass_flow_hi;  //!< kg/s
};

//! A burn and its coast, summarised.
struct Trajectory {
  double burn_time_s = 0, burnout_velocity_m_s = 0, burnout_altitude_m = 0;
  double coast_altitude_m = 0, coast_time_s = 0;
  double apogee_m = 0;
  double apogee_time_s() const { return burn_time_s + coast_time_s; }
};

//! Burn + coast (Eqs. 14-16) from a burnout state.
Trajectory with_coast(const PaperModel& model, const BurnoutState& b);

//! Closed-form constant-q trajectory (Eqs. 5-9, Gauss-Legendre for h_r, Eqs. 14-16).
Trajectory constant_q_trajectory(const PaperModel& model, double q,
                                 Quadrature rule = Quadrature::kValue);
//! Implicit-scheme trajectory at constant mass flow (Eqs. 12c-d, 17), with its nodes when
//! `nodes` is given. @throw LiftoffError below the lift-off flow, PhysicsError as
//! integrate_implicit.
Trajectory constant_flow_implicit_trajectory(const PaperModel& model, double mass_flow,
                                             int intervals, ImplicitSeries* nodes = nullptr);
//! The same trajectory and the exact slope of its apogee, dh/dmdot = dh_r/dmdot + (dh_s/dv_r)
//! dv_r/dmdot (the scheme's sensitivities, docs/theory/derivation.md §5.1, and Eq. 21 corrected):
//! the objective of the constant-flow search. @throw as constant_flow_implicit_trajectory.
struct FlowApogeeSlope {
  Trajectory trajectory;
  double slope = 0;  //!< m per (kg/s)
};
FlowApogeeSlope constant_flow_apogee_and_slope(const PaperModel& model, double mass_flow,
                                               int intervals, ImplicitSeries* nodes = nullptr);
//! The paper's approximate constant-flow trajectory (Eqs. 11-13, Gauss-Legendre, Eqs. 14-16).
Trajectory approximate_flow_trajectory(const PaperModel& model, double mass_flow,
                                       const SolverSettings& s);

//! An error estimate of a reported value: Richardson from N and N/2 (the implicit scheme), or
//! the 20-node quadrature against the 30-node one (core/quadrature.hpp).
struct ErrorEstimate {
  double extrapolated = 0;  //!< (4 h_N - h_{N/2}) / 3, or the 30-node value
  double error = 0;         //!< reported - extrapolated: estimated error of the reported value
};

//! The constant-q strategy at its optimum.
struct ConstantQOptimum {
  double q_lo = 0, q_hi = 0;                  //!< search bounds (m/s)
  ScalarOptimum search;                       //!< NLopt over q, objective Eq. 18 (closed form)
  Trajectory trajectory;                      //!< at search.x
  ErrorEstimate quadrature_error;             //!< apogee error of h_r's quadrature (20 vs 30 nodes)
  ScalarRoot root;                            //!< zero of the corrected dh/dq (Eq. 19)
  std::optional<Trajectory> root_trajectory;  //!< at root.x
  Trajectory implicit;                        //!< implicit scheme with the Eq. 5 flow at search.x
  ImplicitSeries implicit_nodes;              //!< the nodes of `implicit` (the loads read them)
  ErrorEstimate implicit_error;               //!< Richardson on the implicit apogee
};

//! The constant-flow strategy at its optimum.
struct ConstantFlowOptimum {
  double mass_flow_lo = 0, mass_flow_hi = 0;  //!< search bounds (kg/s)
  ScalarOptimum search;           //!< NLopt over mdot, objective: implicit-scheme apogee
  Trajectory trajectory;          //!< implicit scheme at search.x
  ImplicitSeries implicit_nodes;  //!< the nodes of `trajectory` (the loads read them)
  ErrorEstimate implicit_error;   //!< Richardson on the apogee (N vs N/2)
  //! Approximate model (Eqs. 11-13): the root of its corrected dh/dv_r (Eq. 19).
  std::optional<std::string> approximate_unavailable;  //!< why, when the model does not apply
  ScalarRoot approximate_root;                         //!< over v_r
  double approximate_mass_flow = 0;                    //!< Eq. 13 at the root (kg/s)
  Trajectory approximate;                              //!< approximate model at its optimum
  Trajectory flown_at_approximate;  //!< implicit scheme flown at approximate_mass_flow
};

//! Default search bounds of q, in impulsive limits v_j ln r (default_q_bounds).
inline constexpr double kQLowerBound = 1e-3;
inline constexpr double kQUpperBound = 20.0;
//! Default bounds of the constant mass flow: the lower kMassFlowLowerMargin above the lift-off
//! flow m_o g / v_j, the upper kMassFlowUpperFactor lift-off flows or more
//! (default_mass_flow_bounds).
inline constexpr double kMassFlowLowerMargin = 1e-6;
inline constexpr double kMassFlowUpperFactor = 100.0;

//! Default search bounds for q: (kQLowerBound, kQUpperBound) x v_j ln r. The burnout velocity v_r =
//! q tanh(L_r/2) never exceeds the impulsive limit v_j ln r, but q itself can: for light drag the
//! optimum q lies several times above it (e.g. r = 2, Cd 0.9, d 0.1 m: q_opt ~ 4.5 v_j ln r).
std::pair<double, double> default_q_bounds(const PaperModel& model);
//! Default bounds for the constant mass flow: from just above the lift-off flow m_o g / v_j to
//! the larger of 100 lift-off flows and the flow whose Eq. 13 burnout velocity is 2 v_j ln r.
std::pair<double, double> default_mass_flow_bounds(const PaperModel& model,
                                                   const SolverSettings& s);
//! Where the constant-flow search starts (with drag): the flow whose Eq. 13 burnout velocity is
//! (1.47 + 0.37 ln^2 r) x the dry vehicle's terminal speed sqrt(g / k_r), a fit to the
//! numerical optima of the paper's vehicle at Cd = 0.3 ... 3, r = 2 ... 20 (burnout velocity
//! within 2 % for r >= 3 at Cd >= 0.3; 6 % at r = 2). The search is local but converges from
//! far away too, only with more evaluations.
double constant_flow_search_start(const PaperModel& model, const SolverSettings& s);
//! Where the constant-q search starts (with drag): (1 + 0.44 ln r) x the dry vehicle's terminal
//! speed sqrt(g / k_r), a fit to the paper's cases (within 1 % for r = 4, 6, 8).
double constant_q_search_start(const PaperModel& model);

ConstantQOptimum optimize_constant_q(const PaperModel& model, const SolverSettings& s,
                                     const SearchBounds& bounds = {});
ConstantFlowOptimum optimize_constant_flow(const PaperModel& model, const SolverSettings& s,
                                           const SearchBounds& bounds = {});

}  // namespace apogee

#pragma once
// A direct method for the Goddard problem with general dynamics (docs/theory/goddard.md, "Direct
// method"): the mass-flow program is transcribed on N segments (piecewise constant mass flow,
// free segment durations), the flight (the one equation of motion, equation_of_motion.hpp) is
// integrated by fixed-step RK4 (Boost.Odeint's runge_kutta4), and the apogee is
// maximised with NLopt's LD_SLSQP (central finite-difference gradients), warm-started from the
// bang-singular-coast structure of solve_goddard. The problem and its dynamics:
// ascent_problem.hpp.
//
//   dh/dt = v,   m dv/dt = mdot c(h) - D(h, v) - m g(h),   dm/dt = -mdot,   m: m_o -> m_r.

#include <optional>
#include <string>
#include <vector>

#include "apogee/models/equation_of_motion.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/paper/goddard.hpp"
#include "apogee/solvers/ascent_problem.hpp"

namespace apogee {

//! A segment of the program: constant mass flow for a duration.
struct DirectSegment {
  double duration_s = 0;
  double mass_flow_kg_s = 0;
};

//! Numerical settings of the transcription and of the optimiser.
struct DirectSettings {
  int segments = 16;           //!< N
  int steps_per_segment = 8;   //!< RK4 steps per segment, at least min_burn_steps / N
  int min_burn_steps = 512;    //!< lower bound on the RK4 steps of the whole burn
  int coast_steps = 400;       //!< RK4 steps of the coast, in the velocity v_r -> 0
  double xtol_rel = 1e-10;     //!< NLopt xtol_rel on the scaled variables
  double ftol_rel = 1e-15;     //!< NLopt ftol_rel on the scaled apogee gain
  int max_evaluations = 4000;  //!< NLopt maxeval (gradient evaluations count once)
  double min_duration = 1e-9;  //!< lower bound of a segment's duration, times the warm burn time
  double fd_step = 1e-7;       //!< central-difference step in the scaled variables
};

//! The flight of a program: burn (RK4 in time) then coast (RK4 in v down to v = 0).
struct DirectFlight {
  double burn_time_s = 0, burnout_velocity_m_s = 0, burnout_altitude_m = 0;
  double coast_time_s = 0, apogee_m = 0;
  double propellant_kg = 0;  //!< sum of mdot_i dt_i
  //! With path constraints in the problem: each segment's largest dynamic pressure and sensed
  //! acceleration over its RK4 nodes (ends included); empty otherwise.
  std::vector<double> segment_max_q_Pa, segment_max_a_m_s2;
};

//! Flies a program from (h_o, 0, m_o). The coast needs a positive burnout velocity (else the
//! apogee is the burnout altitude).
//! With `samples`, the state after every RK4 step of the burn and of the coast is appended
//! (t, m, mass flow, thrust, v, h; phase kBurn or kCoast), starting with the launch state; each
//! segment after the first starts with a sample of its own flow at the previous one's end time
//! (the thrust steps there).
DirectFlight fly_program(const DirectProblem& problem, const std::vector<DirectSegment>& program,
                         const DirectSettings& settings = {},
                         std::vector<GoddardSample>* samples = nullptr);

//! Result of the direct method.
struct DirectResult {
  std::vector<DirectSegment> program;  //!< the optimised program (propellant exactly m_o - m_r)
  DirectFlight flight;                 //!< its flight; flight.apogee_m is the optimum found
  double warm_start_apogee_m = 0;      //!< apogee of the warm start
  int nlopt_code = 0;                  //!< NLopt's nlopt_result
  std::string status;                  //!< in words (nlopt_result_text)
  int evaluations = 0;                 //!< flights computed (objective and gradients)
  std::vector<std::string> arcs;       //!< what holds each segment (direct_arcs)
  bool converged() const { return nlopt_code > 0; }
};

//! What holds each segment of a direct program, in the indirect structures' names
//! (docs/reference/optimal.md): "impulse" (an unbounded problem's segment shorter than 1e-3 of the
//! burn that burns more than 1e-3 of the propellant), "full_thrust" (the flow on its bound), then
//! the path constraint the segment's peak holds to kActiveLimit, "max_acceleration" before "max_q"
//! (a segment entering or leaving a boundary arc touches q_max at its end node; on the acceleration
//! limit the peak is the segment's own), "coast" (no flow), else "arc" (the flow inside its bounds
//! and no limit active: the singular arc's discretisation); "" for a segment the optimiser shrank
//! to nothing (under 1e-6 of the burn and of the propellant). `flight` is the program's
//! (fly_program: its segment peaks).
std::vector<std::string> direct_arcs(const DirectProblem& problem,
                                     const std::vector<DirectSegment>& program,
                                     const DirectFlight& flight);
//! A constraint is active on a segment whose peak is within this of the limit (relative): SLSQP
//! holds an active one to ~1e-8, and a segment next to a boundary arc stays 1e-3 or more below.
inline constexpr double kActiveLimit = 1e-5;
//! The arcs of direct_arcs joined with "_", consecutive equal names once, "" dropped, "_coast"
//! appended: e.g. "max_acceleration_max_q_arc_max_acceleration_coast".
std::string direct_structure(const std::vector<std::string>& arcs);

//! The semi-analytic optimum of `model` mapped onto `segments` segments: the boost (impulse or
//! full thrust) as the first segment, the singular arc split into equal times.
//! @throw std::invalid_argument if segments < 1.
std::vector<DirectSegment> goddard_warm_start(const PaperModel& model, const GoddardResult& r,
                                              int segments);

//! The paper's model that matches a direct problem at launch (D(h_o, 1) as K, g(h_o), c(h_o)),
//! used to warm-start problems with altitude-dependent models.
PaperModel launch_paper_model(const DirectProblem& problem);

//! Solves the direct problem from `warm_start` (empty: goddard_warm_start of the
//! launch_paper_model and its bound). Does not throw on non-convergence (see status).
//! @throw PhysicsError if m_o <= m_r, or the bound does not lift the rocket off.
DirectResult solve_direct(const DirectProblem& problem, const DirectSettings& settings = {},
                          const std::vector<DirectSegment>& warm_start = {});

}  // namespace apogee

#pragma once
// The truly optimal thrust program for the paper's model (Eq. 1a: constant density, constant
// gravity, constant jet speed): Goddard's problem. Derivation in docs/theory/goddard.md.
//
// Maximise the apogee over the thrust T(t) >= 0 (optionally T <= T_max) for
//   m dv/dt = T - K v^2 - m g,   dm/dt = -T / v_j,   m: m_o -> m_r.
// Pontryagin's principle (H = 0 on a free final time) gives the singular surface
//   S(v, m) = m g - K v^2 (1 + v / v_j) = 0,
// on which the thrust is a function of v alone,
//   T_s(v) = K v^2 (2 v_j + 3 v)(2 v_j + v) / (2 v_j^2 + 4 v_j v + v^2),
// and the velocity decreases in time, dv/dt = -g v (2 v_j + v) / (2 v_j^2 + 4 v_j v + v^2).
// The optimum is: maximal thrust (an impulse when unbounded) from rest until the surface is met,
// the singular arc on it until m = m_r, then the coast (Eqs. 14-16). When the propellant runs out
// before the surface is met, the optimum is maximal thrust throughout.

#include <limits>
#include <optional>
#include <vector>

#include "apogee/models/paper_model.hpp"
#include "apogee/paper/optimum.hpp"

namespace apogee {

//! S(v, m) = m g - K v^2 (1 + v/v_j) (N): positive below the singular surface (thrust wanted).
double goddard_surface_residual(const PaperModel& model, double v, double m);
//! Mass on the singular surface at velocity v: K v^2 (1 + v/v_j) / g (kg).
double goddard_surface_mass(const PaperModel& model, double v);
//! Velocity on the singular surface at mass m > 0 (root of the cubic, m/s); +inf when K = 0.
double goddard_surface_velocity(const PaperModel& model, double m);
//! Thrust that keeps the state on the surface at velocity v, T_s(v) above (N).
double goddard_arc_thrust(const PaperModel& model, double v);
//! dv/dt on the surface at velocity v (negative, m/s^2).
double goddard_arc_acceleration(const PaperModel& model, double v);

//! The singular arc from (t_1, v_1, h_1) on the surface, in closed form (docs/theory/goddard.md):
//!   t(v) = t_1 + [ (v_1 - v) + v_j ln(v_1/v) + v_j ln((2 v_j + v_1)/(2 v_j + v)) ] / g,
//!   h(v) = h_1 + [ (v_1^2 - v^2)/2 + 2 v_j (v_1 - v) - 2 v_j^2 ln((2 v_j + v_1)/(2 v_j + v)) ] /
//!   g, m(v) = goddard_surface_mass(v).  The velocity decreases from v_1 along the arc.
class GoddardArc {
 public:
  GoddardArc(const PaperModel& model, double t_1, double v_1, double h_1);
  double time_at_velocity(double v) const;
  double altitude_at_velocity(double v) const;
  double mass_at_velocity(double v) const { return goddard_surface_mass(model_, v); }
  //! Inverse of time_at_velocity for t >= t_1: Newton on the monotonic t(v), safeguarded by a
  //! bracket, from `guess` when it lies inside the bracket (e.g. the previous sample's v).
  double velocity_at_time(double t, double guess = std::numeric_limits<double>::quiet_NaN()) const;
  double start_velocity() const { return v_1_; }
  double start_time() const { return t_1_; }

 private:
  PaperModel model_;
  double t_1_, v_1_, h_1_;
};

//! Structure of the optimal program.
enum class GoddardStructure {
  kImpulse,        //!< unbounded thrust, propellant exhausted before the surface: pure impulse
  kImpulseArc,     //!< impulse onto the surface, singular arc, coast
  kFullThrust,     //!< bounded thrust, surface never met before burnout: T_max throughout
  kFullThrustArc,  //!< T_max until the surface is met, singular arc, coast
};
const char* to_string(GoddardStructure s);

//! Numerical settings of the bounded (T <= T_max) boost.
struct GoddardSettings {
  int boost_steps = 20000;  //!< RK4 steps over the full-thrust burn time (m_o - m_r) v_j / T_max
};

//! A flight state.
struct GoddardState {
  double t = 0, v = 0, m = 0, h = 0;
};

//! The optimal program of one case and its flight.
struct GoddardResult {
  std::optional<double> max_thrust;  //!< T_max (N), empty when the thrust is unbounded
  GoddardStructure structure = GoddardStructure::kImpulse;
  GoddardState boost_end;   //!< end of the maximal-thrust boost (= start of the arc, if any)
  double impulse_mass = 0;  //!< propellant burnt in the impulse at t = 0 (kg), unbounded only
  bool has_arc = false;
  BurnoutState burnout{};  //!< arc end (or boost end without an arc): t_r, v_r, h_r
  double arc_thrust_start = 0, arc_thrust_end = 0;  //!< T_s at the ends of the arc (N)
  Trajectory trajectory;  //!< burn + coast (Eqs. 14-16); trajectory.apogee_m is the optimum
  GoddardSettings settings;
};

//! Solves the Goddard problem for the paper's model. Unbounded thrust if max_thrust is empty.
//! @throw PhysicsError if m_r >= m_o, v_j <= 0 or K < 0; LiftoffError (a PhysicsError) if
//! T_max <= m_o g.
GoddardResult solve_goddard(const PaperModel& model, std::optional<double> max_thrust = {},
                            const GoddardSettings& settings = {});

//! Phase of a sample of the program.
enum class GoddardPhase {
  kImpulse,
  kBoost,
  kArc,
  kCoast,
  kBurn,             //!< a direct-method segment
  kMaxQ,             //!< on a dynamic-pressure limit (goddard_max_q.hpp)
  kMaxAcceleration,  //!< on an acceleration limit, thrust m a_max + D (indirect_optimal.hpp)
  kMachHold,         //!< on a kink of Cd(Mach), the Mach number held (indirect_optimal.hpp)
};
const char* to_string(GoddardPhase p);

//! One sample of the program. The impulse (unbounded case) is a jump at t = 0 between two
//! samples: the first (phase kImpulse, m = m_o, v = 0) carries impulse_mass, the propellant
//! burnt in the Dirac pulse; thrust and mass_flow are the finite (regular) parts only, so every
//! field stays finite.
struct GoddardSample {
  double t = 0, m = 0, thrust = 0, mass_flow = 0, v = 0, h = 0;
  double impulse_mass = 0;
  GoddardPhase phase = GoddardPhase::kArc;
};

//! The program as a time series: `points_per_phase` (>= 2) samples per phase (boost, arc and,
//! if include_coast, coast to the apogee), in increasing time; phase ends are shared samples.
std::vector<GoddardSample> sample_goddard(const PaperModel& model, const GoddardResult& result,
                                          int points_per_phase = 101, bool include_coast = true);

}  // namespace apogee

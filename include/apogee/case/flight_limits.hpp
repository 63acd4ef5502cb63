#pragma once
// Flight loads and limits (docs/reference/limits.md, docs/theory/limits.md): the peak thrust,
// sensed axial acceleration, dynamic pressure and Mach number of a flight, the spec's limits on
// them, and the optimum of a one-parameter family of burns among those within the limits.

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "apogee/case/case_spec.hpp"
#include "apogee/models/flight_model.hpp"
#include "apogee/paper/optimum.hpp"
#include "apogee/solvers/plane_flight.hpp"

namespace apogee {

struct TimeSeries;

//! The largest value of a quantity along a flight and when it occurs (NaN: not known, e.g. the
//! Mach number without a speed of sound, or the thrust of an impulse).
struct Peak {
  double value = std::nan("");
  double time_s = std::nan("");
};

//! The loads of one flight. An impulse (the unbounded optimal program) has unbounded thrust and
//! acceleration: `impulse` is set and those peaks are NaN.
struct FlightLoads {
  Peak thrust_N, acceleration_m_s2, dynamic_pressure_Pa, mach;
  bool impulse = false;
  //! The shortest burn phase (s), for flagging impulse-like programs; NaN when not known.
  double shortest_phase_s = std::nan("");
};

//! Where the loads of a flight may have a kink (a jump of their slope) that no phase boundary
//! marks, each list ascending: the rows of a tabulated thrust or mass flow (times, s), the kinks
//! of a Cd(Mach) table (Mach numbers) and of the atmosphere (altitudes above the launch site,
//! m). A thrust curve's rows make kinks in the thrust and the acceleration; a Cd(Mach) kink in
//! the drag and the acceleration; the atmosphere's in the dynamic pressure, the drag and the
//! Mach number.
struct LoadKinks {
  std::vector<double> time_s, mach, altitude_m;
};
//! The kinks of the model's Cd(Mach) and atmosphere (no times).
LoadKinks load_kinks(const FlightModel& model);

//! Peaks of the series' columns (thrust_N, a_m_s2, dynamic_pressure_Pa, mach; the derived ones
//! filled in). Each peak is the largest sample, refined only where the load is smooth across it
//! and its neighbours: the same phase, increasing times (a repeated time marks a step of the
//! thrust), and none of the series' kinks strictly between the first and the last (in time, in
//! Mach number, in altitude). Refined by the lower of the two cubics through it, its neighbours
//! and one sample more on either side where those are in the piece too (an error of the order
//! of the step to the fourth power), else by the parabola through the three (the step cubed),
//! by no more than the samples' spread. A kink's peak is its sample (the rows of a thrust curve
//! are samples), never a polynomial across it: the peak does not pass what the flight reaches
//! but by the refinement's error, and a peak at a kink between two samples is the larger
//! sample, below it. A row with impulse propellant (the extra column impulse_propellant_kg > 0)
//! marks an impulse.
FlightLoads loads_of(const TimeSeries& series);

//! loads_of's peak of one column over samples of one phase of a flight without kinks (the
//! paper's model: constant air and Cd), taken as they come (no series kept): the same largest
//! sample and the same parabola through its neighbours.
class PeakTracker {
 public:
  void add(double t, double y) {  // inline, plain members: the loads add four peaks a node
    if (std::isfinite(y) && (!found_ || y > best_.y)) {
      before_[0] = last_[0];
      before_[1] = last_[1];
      before_count_ = last_count_;
      best_ = {t, y};
      found_ = true;
      after_count_ = 0;
    } else if (found_ && after_count_ < 2) {
      after_[after_count_++] = {t, y};
    }
    last_[0] = last_[1];
    last_[1] = {t, y};
    last_count_ = last_count_ < 2 ? last_count_ + 1 : 2;
  }
  Peak peak() const;

 private:
  struct Sample {
    double t, y;
  };
  // The last two samples, the two before the best (the nearer second), the two after it.
  Sample last_[2] = {}, before_[2] = {}, best_{0, 0}, after_[2] = {};
  int last_count_ = 0, before_count_ = 0, after_count_ = 0;
  bool found_ = false;
};

//! The spec's limits on the loads (engine.max_thrust_to_weight, vehicle.max_acceleration_g,
//! vehicle.max_dynamic_pressure_Pa) in SI units; empty members: no limit. An acceleration limit
//! above g / solver.rtol (1e10 launch weights at the default rtol 1e-10) is none: a program it
//! binds is an impulse (or a boost as violent), and the boost at that acceleration that would
//! replace it, Delta v / a_max, lasts less than rtol of the flight's time scale Delta v / g and
//! costs less than rtol of its apogee: below what the solvers resolve, and beyond what they
//! integrate (1e300 g overflowed the acceleration arc).
struct FlightLimits {
  std::optional<double> thrust_N, acceleration_m_s2, dynamic_pressure_Pa;
  bool any() const { return thrust_N || acceleration_m_s2 || dynamic_pressure_Pa; }
};
FlightLimits flight_limits(const CaseSpec& spec);
//! True when the spec limits the dynamic pressure or the acceleration (state constraints of the
//! optimal program, docs/theory/limits.md §3).
bool has_path_limits(const CaseSpec& spec);
//! The limits a flight breaks, by their spec key ("engine.max_thrust_to_weight", ...), allowing
//! kLimitSlack (relative). An impulse breaks a thrust or acceleration limit.
std::vector<std::string> broken_limits(const FlightLoads& loads, const FlightLimits& limits);
//! How far (relative) a program may pass a limit before broken_limits lists it: the direct
//! method's path constraints hold at its RK4 nodes, and its peaks between them (the refinement)
//! pass the limit by ~1e-6.
inline constexpr double kLimitSlack = 1e-5;

//! The limits a flight reaches: its peak load within kLimitReached (relative) of the limit, or
//! beyond it; the limits that bind a program that flies on them (an optimal program's boundary
//! arcs, full thrust at the thrust bound).
std::vector<std::string> reached_limits(const FlightLoads& loads, const FlightLimits& limits);
//! How close (relative) a peak must come to its limit to have reached it: the boundary arcs
//! hold a limit to the integrator's tolerance (1e-10), the direct method's nodes to its
//! optimizer's (1e-6), so 1e-4 tells a limit flown on from one kept with a margin.
inline constexpr double kLimitReached = 1e-4;

//! Peak acceleration (in g0) above which, or a burn phase shorter than which, a program is
//! flagged as impulse-like: a mathematical optimum, not a flyable burn.
inline constexpr double kImpulseLikeAcceleration_g = 100.0;
inline constexpr double kImpulseLikePhase_s = 1e-3;
//! Why a flight is impulse-like (an impulse, a peak above kImpulseLikeAcceleration_g, a phase
//! shorter than kImpulseLikePhase_s), or nothing.
std::optional<std::string> impulse_like(const FlightLoads& loads);

//! One burn of a family at parameter x, flown with its series (derived columns filled in).
struct FamilyFlight {
  Trajectory trajectory;
  FlightLoads loads;
  std::optional<PlaneFlight> plane;  //!< a flight in the launch plane: its own answers
};

//! The optimum of a family among the burns within the limits.
struct LimitedOptimum {
  double decision = 0;         //!< the parameter flown
  FamilyFlight flight;         //!< at `decision`
  std::string active;          //!< the binding limit's spec key; empty when none binds
  FamilyFlight unconstrained;  //!< at the unconstrained optimum x_opt
  double unconstrained_decision = 0;
  //! Why no burn of the family keeps within the limits (even the mildest breaks `active`);
  //! empty when one does. Then decision and flight are the unconstrained optimum's.
  std::string infeasible;
};

//! The family's optimum x_opt within the limits. The loads of the families apogee flies grow
//! with x near the optimum (q, the mass flow) or fall with it (a motor's time scale:
//! `loads_grow` false), and the apogee falls away from x_opt on both sides, so: when x_opt is
//! within the limits it is the answer; otherwise the answer is the burn nearest to x_opt, on
//! the mild side, at which every limit holds: steps of 5 % from x_opt towards `feasible_end`
//! (lo for growing loads, hi for falling ones; 25 % after 20 steps) until every limit holds,
//! then the root of the largest excess (load / limit - 1) in that step by TOMS 748. The active
//! limit is the one that binds there. When even `feasible_end` breaks a limit, no burn of the
//! family is within them: `infeasible` says so, naming the limit.
LimitedOptimum limited_optimum(const std::function<FamilyFlight(double)>& fly, double x_opt,
                               double feasible_end, bool loads_grow, const FlightLimits& limits,
                               const char* family);

}  // namespace apogee

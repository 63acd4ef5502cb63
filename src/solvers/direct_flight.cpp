// The flight of a direct program (fly_program, direct_optimal.hpp): the burn by fixed-step RK4
// in time, segment by segment, then the coast by RK4 in the velocity down to v = 0.
#include "apogee/solvers/direct_optimal.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "apogee/models/ascent_steppers.hpp"

namespace apogee {
namespace {

namespace odeint = boost::numeric::odeint;

// Appends the samples of a direct-method flight (nothing without a sample vector).
struct DirectRecorder {
  const AscentDynamics& d;
  std::vector<GoddardSample>* samples;
  void operator()(GoddardPhase phase, double t, const AscentState& x, double mdot) const {
    if (samples == nullptr)
      return;
    GoddardSample out;
    out.t = t;
    out.m = x[kMass];
    out.mass_flow = mdot;
    out.thrust = mdot * d.exhaust_velocity(x[kAltitude]);
    out.v = x[kVelocity];
    out.h = x[kAltitude];
    out.phase = phase;
    samples->push_back(out);
  }
};

// The burn: RK4 on the one equation of motion, `sub` equal steps per segment. The mass is
// linear in t, so the integrated mass is replaced by its exact value at each segment's end.
AscentState fly_burn(const DirectProblem& problem, const std::vector<DirectSegment>& program,
                     int sub, const DirectRecorder& record, DirectFlight& f) {
  AscentState x(problem.h_o, 0.0, problem.m_o);
  double m = problem.m_o;
  double t = 0.0;
  record(GoddardPhase::kBurn, 0.0, x, program.empty() ? 0.0 : program.front().mass_flow_kg_s);
  AscentRk4 rk4;
  for (const DirectSegment& seg : program) {
    const double mdot = seg.mass_flow_kg_s;
    const double dt = seg.duration_s / sub;
    const auto rhs =
        ascent_ode(problem.dynamics, [mdot](const AscentState&, const LocalConditions& c) {
          return constant_mass_flow(mdot, c);
        });
    const bool paths = problem.max_dynamic_pressure_Pa || problem.max_acceleration_m_s2;
    double q_max = 0.0, a_max = -std::numeric_limits<double>::infinity();
    auto loads = [&](const AscentState& y) {  // the path-constrained quantities at a node
      if (!paths)
        return;
      const double h = y[kAltitude], v = y[kVelocity];
      if (problem.dynamics.density)
        q_max = std::max(q_max, 0.5 * problem.dynamics.density(h) * v * v);
      a_max = std::max(
          a_max,
          (mdot * problem.dynamics.exhaust_velocity(h) - problem.dynamics.drag(h, v)) / y[kMass]);
    };
    loads(x);
    if (&seg != &program.front())
      record(GoddardPhase::kBurn, t, x, mdot);  // the step of the thrust: both sides sampled
    for (int k = 0; k < sub; ++k) {
      rk4.do_step(rhs, x, t + dt * k, dt);
      record(GoddardPhase::kBurn, t + dt * (k + 1), x, mdot);
      loads(x);
    }
    if (paths) {
      f.segment_max_q_Pa.push_back(q_max);
      f.segment_max_a_m_s2.push_back(a_max);
    }
    m -= mdot * seg.duration_s;
    x[kMass] = m;
    t += seg.duration_s;
    f.propellant_kg += mdot * seg.duration_s;
  }
  f.burn_time_s = t;
  f.burnout_velocity_m_s = x[kVelocity];
  f.burnout_altitude_m = x[kAltitude];
  f.apogee_m = x[kAltitude];
  return x;
}

// The coast in the velocity: d(h, t)/dv = (v, 1) / a with a = dv/dt of the one equation of
// motion (no thrust, a < 0 for v >= 0), RK4 from v_r down to exactly 0 in `steps` steps, so
// that the apogee is a smooth function of the burnout state.
void fly_coast(const DirectProblem& problem, AscentState x, int steps, const DirectRecorder& record,
               DirectFlight& f) {
  const double m_r = problem.m_o - f.propellant_kg;
  x[kMass] = m_r;
  const auto in_velocity = [&](const Eigen::Vector2d& y, Eigen::Vector2d& dydv, double v) {
    const AscentState s(y[0], v, m_r);
    const double a = ascent_rate(s, local_conditions(problem.dynamics, s), coasting())[kVelocity];
    dydv = {v / a, 1.0 / a};
  };
  odeint::runge_kutta4<Eigen::Vector2d, double, Eigen::Vector2d, double,
                       odeint::vector_space_algebra>
      rk4;
  const double v_r = x[kVelocity];
  const double dv = -v_r / steps;
  Eigen::Vector2d y(x[kAltitude], 0.0);  // (h, coast time)
  for (int k = 0; k < steps; ++k) {
    rk4.do_step(in_velocity, y, v_r + k * dv, dv);
    x = {y[0], k + 1 == steps ? 0.0 : v_r + (k + 1) * dv, m_r};
    record(GoddardPhase::kCoast, f.burn_time_s + y[1], x, 0.0);
  }
  f.coast_time_s = y[1];
  f.apogee_m = y[0];
}

}  // namespace

DirectFlight fly_program(const DirectProblem& problem, const std::vector<DirectSegment>& program,
                         const DirectSettings& settings, std::vector<GoddardSample>* samples) {
  const int n_seg = std::max<int>(1, static_cast<int>(program.size()));
  const int sub = std::max(settings.steps_per_segment,
                           (settings.min_burn_steps + n_seg - 1) / std::max(1, n_seg));
  const DirectRecorder record{problem.dynamics, samples};
  DirectFlight f;
  const AscentState burnout = fly_burn(problem, program, sub, record, f);
  if (burnout[kVelocity] > 0.0) {
    fly_coast(problem, burnout, std::max(2, settings.coast_steps), record, f);
  }
  return f;
}

}  // namespace apogee

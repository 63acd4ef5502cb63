// The case pipeline of a flight in the launch plane (docs/theory/plane.md): the motor, constant
// flow and constant q flown by fly_plane, their searches and limits as the vertical ones.

#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "apogee/case/general_optimum.hpp"
#include "apogee/core/error.hpp"
#include "paper_case.hpp"

namespace apogee {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// The series of a flight's samples: the state columns, the derived ones from the air around the
// rocket, the plane's own as extras, and the kinks of the model and of a thrust curve.
TimeSeries plane_series(const PlaneModel& p, const PlaneBurn& burn,
                        const std::vector<PlaneSample>& samples) {
  TimeSeries s;
  s.reserve(samples.size());
  std::vector<double> x, vx, vz, pitch, alpha;
  for (const PlaneSample& k : samples) {
    const double speed = std::hypot(k.x[kVx], k.x[kVz]);
    s.push(k.phase, k.t_s, k.x[kPlaneMass], k.propulsion.mass_flow_kg_s, k.propulsion.thrust_N,
           speed, k.x[kHeight]);
    const bool held = std::string(k.phase) == "pad";
    s.a_m_s2.push_back(held ? k.air.gravity_m_s2
                            : (k.propulsion.thrust_N - k.air.drag_N) / k.x[kPlaneMass]);
    s.mach.push_back(k.air.mach);
    s.dynamic_pressure_Pa.push_back(k.air.dynamic_pressure_Pa);
    s.drag_N.push_back(k.air.drag_N);
    x.push_back(k.x[kDownrange]);
    vx.push_back(k.x[kVx]);
    vz.push_back(k.x[kVz]);
    // The fall follows no attitude (docs/theory/plane.md, section 5): no pitch, no angle.
    const bool falling = std::string(k.phase) == "descent";
    const Eigen::Vector2d e = plane_axis(p, k.x);
    pitch.push_back(falling ? kNoValue : std::atan2(e[1], e[0]) * kDegPerRad);
    alpha.push_back(falling ? kNoValue : k.air.alpha_rad * kDegPerRad);
  }
  s.extras = {{"x_m", x},
              {"vx_m_s", vx},
              {"vz_m_s", vz},
              {"pitch_deg", pitch},
              {"angle_of_attack_deg", alpha}};
  const LoadKinks kinks = load_kinks(p.flight);
  s.kinks.mach = kinks.mach;
  s.kinks.altitude_m = kinks.altitude_m;
  if (burn.law == PlaneBurn::Law::kMotor) {
    for (double t : burn.motor->curve.times())
      s.kinks.time_s.push_back(burn.parameter * t);
  }
  return s;
}

// The series up to the apogee: the loads are the ascent's, as the vertical flight's.
TimeSeries ascent_of(TimeSeries s) {
  std::size_t n = 0;
  while (n < s.size() && s.phase[n] != "descent")
    ++n;
  auto cut = [n](auto& column) {
    if (column.size() > n)
      column.resize(n);
  };
  cut(s.phase), cut(s.t_s), cut(s.mass_kg), cut(s.mass_flow_kg_s), cut(s.thrust_N), cut(s.v_m_s);
  cut(s.h_m), cut(s.a_m_s2), cut(s.mach), cut(s.dynamic_pressure_Pa), cut(s.drag_N);
  for (auto& e : s.extras)
    cut(e.values);
  return s;
}

}  // namespace

PlaneCaseSolver::PlaneCaseSolver(const CaseSpec& spec)
    : CaseSolver(spec), model_(plane_model(spec)) {}

PlaneBurn PlaneCaseSolver::burn_of(Strategy strategy, double decision) const {
  switch (strategy) {
    case Strategy::kConstantQ:
      return {PlaneBurn::Law::kConstantQ, decision, nullptr};
    case Strategy::kConstantMdot:
      return {PlaneBurn::Law::kConstantFlow, decision, nullptr};
    case Strategy::kThrustCurve:
      if (!spec_.motor)
        throw PhysicsError("the motor strategy needs a motor (engine.thrust_curve)");
      return {PlaneBurn::Law::kMotor, decision, &*spec_.motor};
    case Strategy::kOptimal:
      break;
  }
  throw_not_one_parameter(strategy);
}

FamilyFlight PlaneCaseSolver::fly_burn(const PlaneBurn& burn, const AdaptiveSettings& settings,
                                       TimeSeries* series) const {
  std::vector<PlaneSample> samples;
  FamilyFlight f;
  f.plane = fly_plane(model_, burn, settings, &samples);
  f.trajectory = f.plane->trajectory;
  TimeSeries s = plane_series(model_, burn, samples);
  f.loads = loads_of(ascent_of(s));
  if (series)
    *series = std::move(s);
  return f;
}

FamilyTrajectory PlaneCaseSolver::family_trajectory(Strategy strategy) const {
  return [this, strategy](double x, const AdaptiveSettings& s) {
    return fly_plane(model_, burn_of(strategy, x), s).trajectory;
  };
}

StrategyOptimum PlaneCaseSolver::family_optimum(Strategy strategy,
                                                const SearchBounds& bounds) const {
  const BurnProgram program = family_program(strategy);
  StrategyOptimum r = from_general(
      optimize_family(model_.flight, program, spec_, bounds, family_trajectory(strategy)));
  const FamilyFlyer fly = [&](double x, const AdaptiveSettings& s) {
    return fly_burn(burn_of(strategy, x), s);
  };
  apply_limits(r, fly, program, spec_);  // the plane's answers too, at r.decision
  return r;
}

StrategyOutcome PlaneCaseSolver::constant_q(const SearchBounds& bounds) const {
  return {Strategy::kConstantQ, family_optimum(Strategy::kConstantQ, bounds)};
}

StrategyOutcome PlaneCaseSolver::constant_mdot(const SearchBounds& bounds) const {
  StrategyOptimum r = family_optimum(Strategy::kConstantMdot, bounds);
  const PaperModel launch = model_.flight.at_launch();
  r.thrust_to_weight_at_launch = r.decision * launch.v_j / (launch.m_o * launch.g);
  return {Strategy::kConstantMdot, std::move(r)};
}

StrategyOutcome PlaneCaseSolver::optimal(const SearchBounds& /*bounds: none*/) const {
  throw PhysicsError(
      "the optimal program is not flown from an inclined rail or in wind yet (only straight up "
      "in calm air); the motor, constant flow and constant q are (docs/theory/plane.md)");
}

StrategyOutcome PlaneCaseSolver::thrust_curve(
    const SearchBounds& /*bounds: the motor's own*/) const {
  const MotorFlyer fly = [&](double s, const AdaptiveSettings& settings, FlightLoads* loads) {
    const PlaneBurn burn = burn_of(Strategy::kThrustCurve, s);
    MotorFlight m;
    if (loads) {
      const FamilyFlight f = fly_burn(burn, settings);
      *loads = f.loads;
      m.plane = f.plane;
    } else {
      m.plane = fly_plane(model_, burn, settings);
    }
    m.trajectory = m.plane->trajectory;
    m.liftoff_time_s = m.plane->liftoff_time_s;
    return m;
  };
  return {Strategy::kThrustCurve, optimize_motor(spec_, fly)};
}

FamilyFlight PlaneCaseSolver::fly(Strategy strategy, double decision) const {
  return fly_burn(burn_of(strategy, decision), adaptive_settings(spec_));
}

Simulation PlaneCaseSolver::simulate(
    Strategy strategy, std::optional<double> decision,
    int /*coast_points: the integrator's steps are the rows*/) const {
  if (strategy == Strategy::kOptimal)
    optimal(SearchBounds{});  // throws why
  Simulation sim;
  double x = 1.0;
  if (strategy == Strategy::kThrustCurve) {
    sim.time_scale = x = decision.value_or(1.0);
  } else {
    x = decision ? *decision : optimum_decision(strategy);
    (strategy == Strategy::kConstantQ ? sim.q_m_s : sim.mass_flow_kg_s) = x;
  }
  const FamilyFlight f = fly_burn(burn_of(strategy, x), adaptive_settings(spec_), &sim.series);
  sim.summaries.emplace_back("adaptive", f.trajectory);
  sim.models = models();
  return sim;
}

Curve PlaneCaseSolver::curve(Strategy strategy, const std::vector<double>& phis) const {
  const BurnProgram program = family_program(strategy);
  const FamilyTrajectory fly = family_trajectory(strategy);
  return family_curve(program, optimize_family(model_.flight, program, spec_, {}, fly), fly,
                      adaptive_settings(spec_), phis);
}

std::vector<std::string> PlaneCaseSolver::models() const {
  std::vector<std::string> m = model_.flight.description();
  m.push_back(model_.description());
  return m;
}

SolverDescription PlaneCaseSolver::describe() const {
  SolverDescription d;
  d.methods = {
      {"search",
       "NLopt LN_BOBYQA on ln(x), bounded, objective: the apogee of the flight in the "
       "launch plane"},
      {"integrator",
       fmt::format("Boost.Odeint runge_kutta_dopri5, controlled, steps ending on the rows of a "
                   "thrust curve, rtol {} atol {}",
                   spec_.models.rtol, spec_.models.atol)},
      {"events", "TOMS 748 (Boost.Math) on the Dormand-Prince step from the last accepted state"},
      {"root_finder", kNotApplicable},
      {"implicit_scheme", kNotApplicable},
  };
  if (spec_.motor)
    d.methods.emplace_back(strategy_id(Strategy::kThrustCurve), kMotorMethodText);
  const FlightWords words = {
      .motion =
          model_.stability
              ? "flight in the launch plane (docs/theory/plane.md): a rigid body pitching in the "
                "plane, thrust and the whole drag along the body axis, the normal force -q_bar S "
                "CN_alpha alpha at the centre of pressure, pitch damping; held on the rail until "
                "the force along it is positive, along the rail only, then free; after the "
                "apogee the ballistic fall to the ground"
              : "flight in the launch plane (docs/theory/plane.md): a point mass whose thrust "
                "and drag lie along its velocity (a gravity turn, calm air); held on the rail "
                "until the force along it is positive, along the rail only, then free; after the "
                "apogee the ballistic fall to the ground",
      .constant_q =
          "constant q as a throttle law: thrust = m g(z) + K(z, |w|) q^2 along the "
          "body axis, mass flow = thrust / c(z)",
      .integrator =
          "trajectories from Boost.Odeint's controlled Dormand-Prince 5(4), tolerances "
          "solver.rtol and solver.atol_m, steps ending on the rows of a thrust curve; the rail's "
          "end, burnout (m = m_r), the apogee (V_z = 0) and the impact (z = 0) located by TOMS "
          "748 on the Dormand-Prince step from the last accepted state",
      .last =
          "the paper's closed-form, approximate and implicit solvers and the Eq. 19 roots "
          "are not applicable; left out: roll, yaw and cross wind, the Magnus force, the "
          "Earth's rotation and curvature, a moving centre of mass, jet damping, recovery "
          "devices",
  };
  d.assumptions = general_model_assumptions(model_.flight, spec_, words);
  d.models = models();
  return d;
}

}  // namespace apogee

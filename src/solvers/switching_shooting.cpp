// Shooting on the switching times of a structure found by the direct method
// (switching_shooting.hpp): Newton's method on the apogee's stationarity, and a program's
// structure read from its phases.

#include "apogee/solvers/switching_shooting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "apogee/core/error.hpp"

namespace apogee {
namespace {

// The apogee of a structure with scaled parameters z (p_i = z_i scale_i; below 0 read as 0), or
// empty where it cannot be flown (the rocket falls back, a phase fails).
class ScaledApogee {
 public:
  ScaledApogee(const DirectProblem& problem, const IndirectSettings& settings,
               ProgramStructure structure, Eigen::VectorXd scale)
      : problem_(problem), settings_(settings), s_(std::move(structure)), scale_(std::move(scale)) {
    settings_.check = false;
  }
  std::optional<double> operator()(const Eigen::VectorXd& z) {
    ++flights;
    try {
      return fly_structure(problem_, settings_, at(z)).flight.apogee_m;
    } catch (const PhysicsError&) {
      return std::nullopt;
    }
  }
  ProgramStructure at(const Eigen::VectorXd& z) const {
    ProgramStructure s = s_;
    for (Eigen::Index i = 0; i < z.size(); ++i)
      s.parameters[static_cast<std::size_t>(i)] = std::max(0.0, z[i]) * scale_[i];
    return s;
  }
  const Eigen::VectorXd& scale() const { return scale_; }
  int flights = 0;

 private:
  const DirectProblem& problem_;
  IndirectSettings settings_;
  ProgramStructure s_;
  Eigen::VectorXd scale_;
};

// Central differences of f at z with step d: the gradient and the Hessian (1 + 2n^2 flights).
// Parameters in `pinned` are held. Empty if a neighbour cannot be flown.
struct Derivatives {
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
};
std::optional<Derivatives> derivatives(ScaledApogee& f, const Eigen::VectorXd& z, double f0,
                                       double d, const std::vector<bool>& pinned) {
  const Eigen::Index n = z.size();
  Derivatives out{Eigen::VectorXd::Zero(n), Eigen::MatrixXd::Zero(n, n)};
  auto at = [&](Eigen::Index i, double si, Eigen::Index j, double sj) -> std::optional<double> {
    Eigen::VectorXd y = z;
    y[i] += si * d;
    if (j >= 0)
      y[j] += sj * d;
    return f(y);
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    if (pinned[static_cast<std::size_t>(i)])
      continue;
    const auto up = at(i, 1, -1, 0), down = at(i, -1, -1, 0);
    if (!up || !down)
      return std::nullopt;
    out.g[i] = (*up - *down) / (2.0 * d);
    out.H(i, i) = (*up - 2.0 * f0 + *down) / (d * d);
    for (Eigen::Index j = 0; j < i; ++j) {
      if (pinned[static_cast<std::size_t>(j)])
        continue;
      const auto pp = at(i, 1, j, 1), pm = at(i, 1, j, -1), mp = at(i, -1, j, 1),
                 mm = at(i, -1, j, -1);
      if (!pp || !pm || !mp || !mm)
        return std::nullopt;
      out.H(i, j) = out.H(j, i) = (*pp - *pm - *mp + *mm) / (4.0 * d * d);
    }
  }
  return out;
}

// The Newton step for a maximum from -H's eigendecomposition, its eigenvalues' magnitudes
// floored at 1e-6 of the largest, the step limited to max_step.
Eigen::VectorXd newton_step(const Derivatives& k, double max_step) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(-k.H);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double top = std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
  // |lambda| (saddle-free): a convex direction is climbed, not descended, and with its
  // curvature's length, not the floor's; a flat one gets a step of its (small) slope over the
  // floor.
  const Eigen::VectorXd floored = lambda.cwiseAbs().cwiseMax(1e-6 * top);
  const Eigen::MatrixXd& V = eig.eigenvectors();
  Eigen::VectorXd step = V * (V.transpose() * k.g).cwiseQuotient(floored);
  const double longest = step.cwiseAbs().maxCoeff();
  if (longest > max_step)
    step *= max_step / longest;
  return step;
}

}  // namespace

namespace {

// Holds at 0 each scaled duration below d whose growth by d does not raise the apogee (its
// phase is dropped); one whose growth raises it moves there. The pinned parameters.
std::vector<bool> pin_at_zero(ScaledApogee& f, Eigen::VectorXd& z, double& f0, double d) {
  std::vector<bool> pinned(static_cast<std::size_t>(z.size()), false);
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (z[i] >= d)
      continue;
    Eigen::VectorXd y = z;
    y[i] = z[i] + d;
    if (const std::optional<double> up = f(y); up && *up > f0) {
      z = y;
      f0 = *up;
      continue;
    }
    y[i] = 0.0;  // pinned at 0, where it can be flown
    if (const std::optional<double> at_zero = f(y)) {
      z = y;
      f0 = *at_zero;
      pinned[static_cast<std::size_t>(i)] = true;
    }
  }
  return pinned;
}

// Backtracking from z along `step`: the first of step, step/2, ... (12 halvings) that raises
// the apogee, taken into z and f0; the move made (durations kept >= 0), or empty.
std::optional<Eigen::VectorXd> raise_apogee(ScaledApogee& f, Eigen::VectorXd& z, double& f0,
                                            Eigen::VectorXd step) {
  for (int halvings = 0; halvings < 12; ++halvings, step *= 0.5) {
    const Eigen::VectorXd y = (z + step).cwiseMax(0.0);
    if (const std::optional<double> h = f(y); h && *h > f0) {
      const Eigen::VectorXd move = y - z;
      z = y;
      f0 = *h;
      return move;
    }
  }
  return std::nullopt;
}

// Moves of each switch alone by 10 d, 100 d, ... up to max_step either way: the first that
// raises the apogee is taken into z and f0. True if one did.
bool probe_farther(ScaledApogee& f, Eigen::VectorXd& z, double& f0, double d, double max_step) {
  for (int decade = 1; std::pow(10.0, decade) * d <= max_step * (1.0 + 1e-12); ++decade) {
    const double by = std::pow(10.0, decade) * d;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      for (double sign : {1.0, -1.0}) {
        Eigen::VectorXd y = z;
        y[i] = std::max(0.0, z[i] + sign * by);
        if (y[i] == z[i])
          continue;
        if (const std::optional<double> h = f(y); h && *h > f0) {
          z = y;
          f0 = *h;
          return true;
        }
      }
    }
  }
  return false;
}

// The solution at z: its flight and, under a max-q limit, the largest excess over its steps;
// the gradient at z (central differences, pinned parameters 0) and the stationarity.
void finish(const DirectProblem& problem, const IndirectSettings& settings, ScaledApogee& f,
            const Eigen::VectorXd& z, double f0, double d, const std::vector<bool>& pinned,
            ShootingResult& r) {
  r.structure = f.at(z);
  std::vector<IndirectSample> samples;
  r.program = fly_structure(problem, settings, r.structure, &samples);
  if (const auto q_max = problem.max_dynamic_pressure_Pa) {
    for (const IndirectSample& x : samples) {
      const double q = 0.5 * problem.dynamics.density(x.h) * x.v * x.v;
      r.max_dynamic_pressure_excess = std::max(r.max_dynamic_pressure_excess, q / *q_max - 1.0);
    }
  }
  r.gradient.assign(static_cast<std::size_t>(z.size()), 0.0);
  double largest = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (pinned[static_cast<std::size_t>(i)])
      continue;
    Eigen::VectorXd up = z, down = z;
    up[i] += d;
    down[i] -= d;
    const std::optional<double> h_up = f(up), h_down = f(down);
    // The one-sided slopes: a move either way that raises the apogee at first order, by one
    // that can be flown, makes the point not stationary (at a corner, where a switch meets the
    // event that ends its phase, both sides may fall).
    const double forward = h_up ? (*h_up - f0) / d : 0.0;
    const double backward = h_down ? (f0 - *h_down) / d : 0.0;
    const double g = h_up && h_down ? (*h_up - *h_down) / (2.0 * d) : h_up ? forward : backward;
    r.gradient[static_cast<std::size_t>(i)] = g / f.scale()[i];
    largest = std::max({largest, forward, -backward});
  }
  // 1e-2 dh/dz_i: the apogee's first-order gain for a move of 1 % of the scale.
  r.stationarity = 1e-2 * largest / std::abs(r.program.flight.apogee_m);
}

}  // namespace

ShootingResult solve_shooting(const DirectProblem& problem, const IndirectSettings& settings,
                              const ProgramStructure& start, const ShootingSettings& shooting) {
  IndirectSettings quiet = settings;
  quiet.check = false;
  quiet.max_steps = std::min(quiet.max_steps, shooting.max_steps);
  const IndirectResult first = fly_structure(problem, quiet, start);
  const auto n = static_cast<Eigen::Index>(start.parameters.size());
  // Scales: the burn time for durations, c(h_o) for the impulse's speed.
  Eigen::VectorXd scale(n), z(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool impulse = start.phases[static_cast<std::size_t>(i)] == GoddardPhase::kImpulse;
    scale[i] = impulse ? problem.dynamics.exhaust_velocity(problem.h_o) : first.flight.burn_time_s;
    z[i] = start.parameters[static_cast<std::size_t>(i)] / scale[i];
  }
  ScaledApogee f(problem, quiet, start, scale);
  double f0 = first.flight.apogee_m;
  const double d = shooting.step;
  std::vector<bool> pinned(static_cast<std::size_t>(n), false);
  ShootingResult r;
  r.status =
      n == 0 ? "no switching time: the structure is its flight" : "the iteration limit was reached";
  for (r.iterations = 0; n > 0 && r.iterations < shooting.max_iterations;) {
    pinned = pin_at_zero(f, z, f0, d);
    const std::optional<Derivatives> k = derivatives(f, z, f0, d, pinned);
    ++r.iterations;
    std::optional<Eigen::VectorXd> step;
    if (k)
      step = raise_apogee(f, z, f0, newton_step(*k, shooting.max_step));
    if (step && step->cwiseAbs().maxCoeff() >= shooting.xtol)
      continue;
    // Newton's method has stopped: the structure's apogee has corners where events end phases,
    // so before stopping, each switch is probed farther either way.
    if (probe_farther(f, z, f0, d, shooting.max_step))
      continue;
    r.status = !k     ? "a neighbour of the iterate cannot be flown"
               : step ? "the Newton step fell below xtol"
                      : "no step raises the apogee";
    break;
  }
  finish(problem, quiet, f, z, f0, d, pinned, r);
  r.converged = r.stationarity <= shooting.stationarity_tolerance;
  r.flights = f.flights + 2;
  return r;
}

namespace {

// Appends a phase of parameter p, joined with the last one where it is of the same kind (their
// durations add up).
void append_phase(ProgramStructure& s, GoddardPhase kind, double p) {
  if (!s.phases.empty() && s.phases.back() == kind && kind != GoddardPhase::kImpulse) {
    s.parameters.back() += p;
  } else {
    s.phases.push_back(kind);
    s.parameters.push_back(p);
  }
}

// The last phase ends at burnout: its parameter goes.
std::optional<ProgramStructure> ending_at_burnout(ProgramStructure s) {
  if (s.phases.empty())
    return std::nullopt;
  s.parameters.pop_back();
  return s;
}

}  // namespace

std::optional<ProgramStructure> structure_of(const IndirectResult& program) {
  ProgramStructure s;
  for (const IndirectPhase& ph : program.phases) {
    if (ph.kind == GoddardPhase::kCoast)
      break;
    const GoddardPhase kind =
        ph.kind == GoddardPhase::kMaxAcceleration ? GoddardPhase::kBoost : ph.kind;
    append_phase(s, kind,
                 kind == GoddardPhase::kImpulse ? ph.x_end[kVelocity] - ph.x_start[kVelocity]
                                                : ph.t_end - ph.t_start);
  }
  return ending_at_burnout(std::move(s));
}

namespace {

// The phase of a direct segment named `arc` (direct_arcs) that starts in `from` and ends in
// `to`; empty for one of no flow or no time (dropped).
std::optional<GoddardPhase> direct_phase(const AscentDynamics& dyn, const std::string& arc,
                                         const GoddardSample& from, const GoddardSample& to) {
  auto near_kink = [&dyn](const GoddardSample& x) {
    const double mach = x.v / dyn.speed_of_sound(x.h);
    return std::any_of(dyn.kink_mach.begin(), dyn.kink_mach.end(),
                       [mach](double k) { return std::abs(mach - k) <= 0.01 * k; });
  };
  if (arc.empty() || arc == "coast")
    return std::nullopt;
  if (arc == "impulse")
    return GoddardPhase::kImpulse;
  if (arc == "full_thrust" || arc == "max_acceleration")
    return GoddardPhase::kBoost;
  if (arc == "max_q")
    return GoddardPhase::kMaxQ;
  if (!dyn.kink_mach.empty() && near_kink(from) && near_kink(to))
    return GoddardPhase::kMachHold;
  return GoddardPhase::kArc;
}

}  // namespace

ProgramStructure structure_from_direct(const DirectProblem& problem, const DirectResult& direct,
                                       const DirectSettings& settings) {
  std::vector<GoddardSample> samples;
  fly_program(problem, direct.program, settings, &samples);
  // The state at time t of the burn (the last sample at or before it).
  auto state_at = [&](double t) {
    const auto after = std::upper_bound(samples.begin(), samples.end(), t,
                                        [](double tt, const GoddardSample& s) { return tt < s.t; });
    return after == samples.begin() ? samples.front() : *std::prev(after);
  };
  ProgramStructure s;
  double t = 0.0;
  for (std::size_t i = 0; i < direct.program.size(); ++i) {
    const DirectSegment& seg = direct.program[i];
    const std::string arc = i < direct.arcs.size() ? direct.arcs[i] : "arc";
    const std::optional<GoddardPhase> kind =
        direct_phase(problem.dynamics, arc, state_at(t), state_at(t + seg.duration_s));
    t += seg.duration_s;
    if (!kind || (*kind == GoddardPhase::kImpulse && i > 0))
      continue;  // no flow, or a jump after launch (not a parameter of a structure)
    if (*kind == GoddardPhase::kImpulse) {  // the speed the impulse reaches
      const double c = problem.dynamics.exhaust_velocity(problem.h_o);
      const double burnt = seg.mass_flow_kg_s * seg.duration_s;
      append_phase(s, *kind, c * std::log(problem.m_o / (problem.m_o - burnt)));
    } else {
      append_phase(s, *kind, seg.duration_s);
    }
  }
  std::optional<ProgramStructure> out = ending_at_burnout(std::move(s));
  if (!out)
    throw PhysicsError("structure_from_direct: the direct program burns nothing");
  return *out;
}

}  // namespace apogee

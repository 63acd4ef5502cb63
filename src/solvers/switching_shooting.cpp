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

// The Newton step for a maximum: -H's eigenvalues floored (a flat or convex direction gets a
// gradient step of the floor's length), the step limited to max_step.
Eigen::VectorXd newton_step(const Derivatives& k, double max_step) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(-k.H);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double top = std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::VectorXd floored = lambda.cwiseMax(1e-6 * top);
  const Eigen::MatrixXd& V = eig.eigenvectors();
  Eigen::VectorXd step = V * (V.transpose() * k.g).cwiseQuotient(floored);
  const double longest = step.cwiseAbs().maxCoeff();
  if (longest > max_step)
    step *= max_step / longest;
  return step;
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
  Derivatives k{Eigen::VectorXd::Zero(n), Eigen::MatrixXd::Zero(n, n)};
  r.status = "the iteration limit was reached";
  if (n == 0)
    r.status = "no switching time: the structure is its flight";
  for (r.iterations = 0; n > 0 && r.iterations < shooting.max_iterations; ++r.iterations) {
    // A phase of no time whose apogee falls as it grows stays at 0 (its phase is dropped).
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto u = static_cast<std::size_t>(i);
      pinned[u] = false;
      if (z[i] < d) {
        Eigen::VectorXd y = z;
        y[i] = z[i] + d;
        const std::optional<double> up = f(y);
        pinned[u] = !up || *up <= f0;
        if (!pinned[u])
          z[i] = y[i], f0 = *up;
      }
    }
    const std::optional<Derivatives> next = derivatives(f, z, f0, d, pinned);
    if (!next) {
      r.status = "a neighbour of the iterate cannot be flown";
      break;
    }
    k = *next;
    Eigen::VectorXd step = newton_step(k, shooting.max_step);
    // Backtracking: the first of step, step/2, ... that raises the apogee.
    bool moved = false;
    for (int halvings = 0; halvings < 12 && !moved; ++halvings, step *= 0.5) {
      Eigen::VectorXd y = (z + step).cwiseMax(0.0);
      const std::optional<double> h = f(y);
      if (h && *h > f0) {
        z = y;
        f0 = *h;
        moved = true;
      }
    }
    if (!moved || step.cwiseAbs().maxCoeff() < shooting.xtol) {
      r.status = moved ? "the Newton step fell below xtol" : "no step raises the apogee";
      ++r.iterations;
      break;
    }
  }
  r.structure = f.at(z);
  std::vector<IndirectSample> samples;
  r.program = fly_structure(problem, quiet, r.structure, &samples);
  if (const auto q_max = problem.max_dynamic_pressure_Pa) {
    for (const IndirectSample& x : samples) {
      const double q = 0.5 * problem.dynamics.density(x.h) * x.v * x.v;
      r.max_dynamic_pressure_excess = std::max(r.max_dynamic_pressure_excess, q / *q_max - 1.0);
    }
  }
  r.gradient.resize(static_cast<std::size_t>(n));
  double largest = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    r.gradient[static_cast<std::size_t>(i)] = k.g[i] / scale[i];
    largest = std::max(largest, std::abs(k.g[i]));
  }
  // |dh/dz_i| 1e-2: the apogee's first-order change for a move of 1 % of the scale.
  r.stationarity = 1e-2 * largest / std::abs(r.program.flight.apogee_m);
  r.converged = r.stationarity <= shooting.stationarity_tolerance &&
                r.max_dynamic_pressure_excess <= settings.condition_tolerance;
  r.flights = f.flights + 2;
  return r;
}

std::optional<ProgramStructure> structure_of(const IndirectResult& program) {
  ProgramStructure s;
  for (const IndirectPhase& ph : program.phases) {
    if (ph.kind == GoddardPhase::kCoast)
      break;
    if (ph.kind == GoddardPhase::kImpulse && ph.t_start > 0.0)
      return std::nullopt;  // a jump across a kink: not a parameter of a structure
    const GoddardPhase kind =
        ph.kind == GoddardPhase::kMaxAcceleration ? GoddardPhase::kBoost : ph.kind;
    const double p = kind == GoddardPhase::kImpulse ? ph.x_end[kVelocity] : ph.t_end - ph.t_start;
    if (!s.phases.empty() && s.phases.back() == kind) {
      s.parameters.back() += p;
    } else {
      s.phases.push_back(kind);
      s.parameters.push_back(p);
    }
  }
  if (s.phases.empty())
    return std::nullopt;
  s.parameters.pop_back();
  return s;
}

ProgramStructure structure_from_direct(const DirectProblem& problem, const DirectResult& direct) {
  const AscentDynamics& dyn = problem.dynamics;
  std::vector<GoddardSample> samples;
  fly_program(problem, direct.program, DirectSettings{}, &samples);
  // The state at time t of the burn (the last sample at or before it).
  auto state_at = [&](double t) {
    const auto after = std::upper_bound(samples.begin(), samples.end(), t,
                                        [](double tt, const GoddardSample& s) { return tt < s.t; });
    return after == samples.begin() ? samples.front() : *std::prev(after);
  };
  auto near_kink = [&](const GoddardSample& s) {
    if (dyn.kink_mach.empty())
      return false;
    const double mach = s.v / dyn.speed_of_sound(s.h);
    return std::any_of(dyn.kink_mach.begin(), dyn.kink_mach.end(),
                       [mach](double k) { return std::abs(mach - k) <= 0.01 * k; });
  };
  ProgramStructure s;
  double t = 0.0;
  for (std::size_t i = 0; i < direct.program.size(); ++i) {
    const DirectSegment& seg = direct.program[i];
    const std::string& arc = i < direct.arcs.size() ? direct.arcs[i] : std::string("arc");
    GoddardPhase kind = GoddardPhase::kArc;
    if (arc == "impulse")
      kind = GoddardPhase::kImpulse;
    else if (arc == "full_thrust" || arc == "max_acceleration")
      kind = GoddardPhase::kBoost;
    else if (arc == "max_q")
      kind = GoddardPhase::kMaxQ;
    else if (arc == "arc" && near_kink(state_at(t)) && near_kink(state_at(t + seg.duration_s)))
      kind = GoddardPhase::kMachHold;
    const bool skip = arc.empty() || arc == "coast" || (kind == GoddardPhase::kImpulse && i > 0);
    t += seg.duration_s;
    if (skip)
      continue;
    if (kind == GoddardPhase::kImpulse) {  // the speed the impulse reaches
      const double c = dyn.exhaust_velocity(problem.h_o);
      s.phases.push_back(kind);
      s.parameters.push_back(
          c * std::log(problem.m_o / (problem.m_o - seg.mass_flow_kg_s * seg.duration_s)));
      continue;
    }
    if (!s.phases.empty() && s.phases.back() == kind && kind != GoddardPhase::kImpulse) {
      s.parameters.back() += seg.duration_s;
    } else {
      s.phases.push_back(kind);
      s.parameters.push_back(seg.duration_s);
    }
  }
  if (s.phases.empty())
    throw PhysicsError("structure_from_direct: the direct program burns nothing");
  s.parameters.pop_back();  // the last phase ends at burnout
  return s;
}

}  // namespace apogee

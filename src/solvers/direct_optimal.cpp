// The direct method (direct_optimal.hpp): the warm starts, the transcription of the program on
// N segments and its solution by NLopt's SLSQP, and what holds each segment of the answer.
#include "apogee/solvers/direct_optimal.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlopt.hpp>

#include "apogee/core/error.hpp"
#include "apogee/core/scalar_search.hpp"

namespace apogee {

std::vector<DirectSegment> goddard_warm_start(const PaperModel& model, const GoddardResult& r,
                                              int segments) {
  if (segments < 1) {
    throw std::invalid_argument("goddard_warm_start: segments must be >= 1");
  }
  const double m_p = model.m_o - model.m_r;
  const double t_r = r.burnout.t_r;
  const double t_tiny = 1e-4 * std::max(t_r, 1e-300);
  std::vector<DirectSegment> out;
  if (segments == 1 || !r.has_arc) {
    // One burn at the mean flow of the optimum, or (no arc) the boost split evenly.
    const double t_b = t_r > 0.0 ? t_r : t_tiny;
    for (int i = 0; i < segments; ++i) {
      out.push_back({t_b / segments, m_p / t_b});
    }
    return out;
  }
  const GoddardState& b = r.boost_end;
  // Boost: the impulse as a short segment, or the full-thrust burn.
  const double boost_time = r.max_thrust ? b.t : t_tiny;
  out.push_back({boost_time, (model.m_o - b.m) / boost_time});
  const GoddardArc arc(model, b.t, b.v, b.h);
  const int n_arc = segments - 1;
  double m_prev = b.m;
  for (int i = 1; i <= n_arc; ++i) {
    const double t_i = b.t + (t_r - b.t) * i / n_arc;
    const double m_i = i == n_arc ? model.m_r : arc.mass_at_velocity(arc.velocity_at_time(t_i));
    const double dt = (t_r - b.t) / n_arc;
    out.push_back({dt, (m_prev - m_i) / dt});
    m_prev = m_i;
  }
  return out;
}

PaperModel launch_paper_model(const DirectProblem& p) {
  const double h = p.h_o;
  return {p.m_o, p.m_r, p.dynamics.exhaust_velocity(h), p.dynamics.drag(h, 1.0),
          p.dynamics.gravity(h)};
}

namespace {

// The scaled decision variables: x = (w_0..w_{N-1}, d_0..d_{N-1}); segment i burns the
// propellant m_p w_i / sum(w) (exactly m_p in total) in t_ref d_i.
struct Transcription {
  const DirectProblem* problem = nullptr;
  const DirectSettings* settings = nullptr;
  int n = 0;
  double m_p = 0, t_ref = 0, h_ref = 0;
  int evaluations = 0;

  std::vector<DirectSegment> program(const double* x) const {
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
      sum += x[i];
    std::vector<DirectSegment> prog(n);
    for (int i = 0; i < n; ++i) {
      const double dt = t_ref * x[n + i];
      prog[i] = {dt, m_p * (x[i] / sum) / dt};
    }
    return prog;
  }
  double objective(const double* x) {
    ++evaluations;
    const DirectFlight f = fly_program(*problem, program(x), *settings);
    return (f.apogee_m - problem->h_o) / h_ref;
  }
  // The objective and, with `grad`, its central finite-difference gradient.
  double objective_and_gradient(unsigned dim, const double* xv, double* grad) {
    const double f0 = objective(xv);
    if (grad != nullptr) {
      Eigen::Map<Eigen::VectorXd> g(grad, dim);
      Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(xv, dim);
      for (unsigned j = 0; j < dim; ++j) {
        const double step = settings->fd_step * std::max(1.0, std::abs(xv[j]));
        y[j] = xv[j] + step;
        const double fp = objective(y.data());
        y[j] = xv[j] - step;
        const double fm = objective(y.data());
        y[j] = xv[j];
        g[j] = (fp - fm) / (2.0 * step);
      }
    }
    return f0;
  }
};

// The path constraints g_j(x) <= 0: each segment's peak dynamic pressure over its limit, then
// its peak acceleration over its limit, minus 1; with `grad`, their central differences.
struct PathConstraints {
  Transcription* tr;
  unsigned count() const {
    const DirectProblem& p = *tr->problem;
    return static_cast<unsigned>(tr->n) *
           ((p.max_dynamic_pressure_Pa ? 1u : 0u) + (p.max_acceleration_m_s2 ? 1u : 0u));
  }
  void values(const double* x, double* out) const {
    const DirectProblem& p = *tr->problem;
    ++tr->evaluations;
    const DirectFlight f = fly_program(p, tr->program(x), *tr->settings);
    unsigned j = 0;
    for (int i = 0; p.max_dynamic_pressure_Pa && i < tr->n; ++i)
      out[j++] = f.segment_max_q_Pa[i] / *p.max_dynamic_pressure_Pa - 1.0;
    for (int i = 0; p.max_acceleration_m_s2 && i < tr->n; ++i)
      out[j++] = f.segment_max_a_m_s2[i] / *p.max_acceleration_m_s2 - 1.0;
  }
  void evaluate(unsigned m, double* result, unsigned dim, const double* xv, double* grad) const {
    values(xv, result);
    if (grad == nullptr)
      return;
    std::vector<double> plus(m), minus(m);
    Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(xv, dim);
    for (unsigned k = 0; k < dim; ++k) {
      const double step = tr->settings->fd_step * std::max(1.0, std::abs(xv[k]));
      y[k] = xv[k] + step;
      values(y.data(), plus.data());
      y[k] = xv[k] - step;
      values(y.data(), minus.data());
      y[k] = xv[k];
      for (unsigned j = 0; j < m; ++j)
        grad[j * dim + k] = (plus[j] - minus[j]) / (2.0 * step);  // row-major, NLopt's layout
    }
  }
};

// m_p w_i <= mdot_max t_ref d_i, scaled by m_p: w_i - ratio d_i <= 0, ratio = mdot_max t_ref / m_p.
struct FlowBound {
  unsigned i, n;
  double ratio;
};

// The warm start: the given one, or goddard_warm_start of the launch_paper_model.
std::vector<DirectSegment> warm_program(const DirectProblem& problem,
                                        const DirectSettings& settings,
                                        const std::vector<DirectSegment>& warm_start) {
  if (!warm_start.empty()) {
    return warm_start;
  }
  const PaperModel local = launch_paper_model(problem);
  std::optional<double> t_max;
  if (problem.max_mass_flow) {
    t_max = *problem.max_mass_flow * local.v_j;
  }
  if (problem.max_acceleration_m_s2) {
    // A start near an acceleration limit: thrust a_max m_o (the limit at launch, without drag;
    // later in the burn the optimiser brings it down, starting from a_max m_r left it short of
    // the limit), and above the launch weight so that it lifts off.
    const double t_a =
        std::max(*problem.max_acceleration_m_s2 * problem.m_o, 1.05 * problem.m_o * local.g);
    t_max = t_max ? std::min(*t_max, t_a) : t_a;
  }
  return goddard_warm_start(local, solve_goddard(local, t_max), settings.segments);
}

// Start point and bounds of the scaled variables for the warm start.
struct StartPoint {
  std::vector<double> x, lo, hi;
};
StartPoint start_point(const DirectProblem& problem, const DirectSettings& settings,
                       const std::vector<DirectSegment>& warm, double t_ref) {
  const int n = static_cast<int>(warm.size());
  const auto size = 2 * static_cast<std::size_t>(n);
  StartPoint p{std::vector<double>(size), std::vector<double>(size), std::vector<double>(size)};
  double burnt = 0.0;
  for (const auto& s : warm)
    burnt += s.mass_flow_kg_s * s.duration_s;
  for (int i = 0; i < n; ++i) {
    p.x[i] = std::max(0.0, warm[i].mass_flow_kg_s * warm[i].duration_s / burnt);
    p.lo[i] = 0.0;
    p.hi[i] = 1.0;
    p.lo[n + i] = settings.min_duration;
    p.hi[n + i] = 10.0;
    p.x[n + i] = std::clamp(warm[i].duration_s / t_ref, p.lo[n + i], p.hi[n + i]);
  }
  if (problem.max_mass_flow) {
    // Keep the start feasible: stretch a segment that exceeds the bound.
    const double m_p = problem.m_o - problem.m_r;
    for (int i = 0; i < n; ++i) {
      const double need = m_p * p.x[i] / (*problem.max_mass_flow * t_ref);
      p.x[n + i] = std::min(p.hi[n + i], std::max(p.x[n + i], need));
    }
  }
  return p;
}

// The objective and the constraints of the transcription; `bounds` must outlive `opt`.
void set_up(nlopt::opt& opt, Transcription& tr, std::vector<FlowBound>& bounds,
            PathConstraints& paths) {
  if (paths.count() > 0) {
    opt.add_inequality_mconstraint(
        [](unsigned m, double* result, unsigned dim, const double* xv, double* grad, void* data) {
          static_cast<const PathConstraints*>(data)->evaluate(m, result, dim, xv, grad);
        },
        &paths, std::vector<double>(paths.count(), 1e-10));
  }
  opt.set_max_objective(
      [](unsigned dim, const double* xv, double* grad, void* data) {
        return static_cast<Transcription*>(data)->objective_and_gradient(dim, xv, grad);
      },
      &tr);
  // sum(w) = 1 removes the scale invariance of the fractions; its Jacobian is (1..1, 0..0).
  opt.add_equality_constraint(
      [](unsigned dim, const double* xv, double* grad, void*) {
        const unsigned n2 = dim / 2;
        if (grad != nullptr) {
          Eigen::Map<Eigen::VectorXd> g(grad, dim);
          g.head(n2).setOnes();
          g.tail(dim - n2).setZero();
        }
        double s = -1.0;
        for (unsigned i = 0; i < n2; ++i) {
          s += xv[i];
        }
        return s;
      },
      nullptr, 1e-14);
  for (auto& b : bounds) {
    opt.add_inequality_constraint(
        [](unsigned dim, const double* xv, double* grad, void* data) {
          const auto* bd = static_cast<const FlowBound*>(data);
          if (grad != nullptr) {
            Eigen::Map<Eigen::VectorXd> g(grad, dim);
            g.setZero();
            g[bd->i] = 1.0;
            g[bd->n + bd->i] = -bd->ratio;
          }
          return xv[bd->i] - bd->ratio * xv[bd->n + bd->i];
        },
        &b, 1e-14);
  }
}

// Runs the optimiser from x (updated in place); NLopt's result code, a PhysicsError passed on.
nlopt::result run(nlopt::opt& opt, std::vector<double>& x) {
  double best = 0.0;
  try {
    return opt.optimize(x, best);
  } catch (const nlopt::roundoff_limited&) {
    return nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    return nlopt::FORCED_STOP;
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const PhysicsError*>(&e) != nullptr)
      throw;
    return nlopt::FAILURE;
  }
}

}  // namespace

DirectResult solve_direct(const DirectProblem& problem, const DirectSettings& settings,
                          const std::vector<DirectSegment>& warm_start) {
  check_problem(problem);
  const std::vector<DirectSegment> warm = warm_program(problem, settings, warm_start);
  const int n = static_cast<int>(warm.size());
  const double m_p = problem.m_o - problem.m_r;
  double t_ref = 0.0;
  for (const auto& s : warm)
    t_ref += s.duration_s;
  const DirectFlight warm_flight = fly_program(problem, warm, settings);
  Transcription tr{&problem, &settings, n,
                   m_p,      t_ref,     std::max(warm_flight.apogee_m - problem.h_o, 1e-300)};
  StartPoint start = start_point(problem, settings, warm, t_ref);

  nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(2 * n));
  opt.set_lower_bounds(start.lo);
  opt.set_upper_bounds(start.hi);
  opt.set_xtol_rel(settings.xtol_rel);
  opt.set_ftol_rel(settings.ftol_rel);
  opt.set_maxeval(settings.max_evaluations);
  std::vector<FlowBound> bounds;
  if (problem.max_mass_flow) {
    const double ratio = *problem.max_mass_flow * t_ref / m_p;
    for (int i = 0; i < n; ++i)
      bounds.push_back({static_cast<unsigned>(i), static_cast<unsigned>(n), ratio});
  }
  PathConstraints paths{&tr};
  set_up(opt, tr, bounds, paths);
  const nlopt::result code = run(opt, start.x);

  DirectResult out;
  out.warm_start_apogee_m = warm_flight.apogee_m;
  out.program = tr.program(start.x.data());
  out.flight = fly_program(problem, out.program, settings);
  if (paths.count() == 0 && !(out.flight.apogee_m >= warm_flight.apogee_m)) {
    // Never report worse than the start (a failed or round-off-limited run); under path
    // constraints the start need not be feasible, so the optimiser's point stands.
    out.program = warm;
    out.flight = warm_flight;
  }
  out.nlopt_code = static_cast<int>(code);
  out.status = nlopt_result_text(out.nlopt_code);
  out.evaluations = tr.evaluations;
  out.arcs = direct_arcs(problem, out.program, out.flight);
  return out;
}

std::vector<std::string> direct_arcs(const DirectProblem& problem,
                                     const std::vector<DirectSegment>& program,
                                     const DirectFlight& flight) {
  const double propellant = problem.m_o - problem.m_r;
  const double burn = flight.burn_time_s;
  auto on = [](const std::vector<double>& peaks, std::size_t i,
               const std::optional<double>& limit) {
    return limit && i < peaks.size() && peaks[i] >= *limit * (1.0 - kActiveLimit);
  };
  std::vector<std::string> arcs;
  for (std::size_t i = 0; i < program.size(); ++i) {
    const DirectSegment& s = program[i];
    const double burnt = s.mass_flow_kg_s * s.duration_s;
    std::string arc;
    if (s.duration_s < 1e-6 * burn && burnt < 1e-6 * propellant)
      arc = "";
    else if (!problem.max_mass_flow && s.duration_s < 1e-3 * burn && burnt > 1e-3 * propellant)
      arc = "impulse";
    else if (problem.max_mass_flow && s.mass_flow_kg_s >= *problem.max_mass_flow * (1.0 - 1e-9))
      arc = "full_thrust";
    else if (on(flight.segment_max_a_m_s2, i, problem.max_acceleration_m_s2))
      arc = "max_acceleration";
    else if (on(flight.segment_max_q_Pa, i, problem.max_dynamic_pressure_Pa))
      arc = "max_q";
    else
      arc = s.mass_flow_kg_s > 0.0 ? "arc" : "coast";
    arcs.push_back(std::move(arc));
  }
  return arcs;
}

std::string direct_structure(const std::vector<std::string>& arcs) {
  std::string out, last;
  for (const std::string& a : arcs) {
    if (a.empty() || a == last)
      continue;
    out += a + "_";
    last = a;
  }
  return out + "coast";
}

}  // namespace apogee

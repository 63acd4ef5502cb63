#include "apogee/solvers/indirect_optimal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/core/scalar_search.hpp"
#include "apogee/models/ascent_steppers.hpp"

namespace apogee {

DynamicsPartials partials_by_differences(const AscentDynamics& d, double h, double v, double dh,
                                         double dv) {
  DynamicsPartials p;
  const double d0 = d.drag(h, v);
  const double d_hp = d.drag(h + dh, v), d_hm = d.drag(h - dh, v);
  const double d_vp = d.drag(h, v + dv), d_vm = d.drag(h, v - dv);
  p.D = d0;
  p.D_h = (d_hp - d_hm) / (2.0 * dh);
  p.D_v = (d_vp - d_vm) / (2.0 * dv);
  p.D_vv = (d_vp - 2.0 * d0 + d_vm) / (dv * dv);
  p.D_hv = (d.drag(h + dh, v + dv) - d.drag(h + dh, v - dv) - d.drag(h - dh, v + dv) +
            d.drag(h - dh, v - dv)) /
           (4.0 * dh * dv);
  p.g = d.gravity(h);
  p.g_h = (d.gravity(h + dh) - d.gravity(h - dh)) / (2.0 * dh);
  const double c_p = d.exhaust_velocity(h + dh), c_m = d.exhaust_velocity(h - dh);
  p.c = d.exhaust_velocity(h);
  p.c_h = (c_p - c_m) / (2.0 * dh);
  p.c_hh = (c_p - 2.0 * p.c + c_m) / (dh * dh);
  return p;
}

// docs/goddard.md, Eq. G1 and its gradient: S = m A(h, v) + B(h, v).
SurfacePoint singular_surface(const DynamicsPartials& p, double v, double m) {
  const double A = p.g - v * v * p.c_h / p.c;
  const double B = p.D - v * p.D_v - v * p.D / p.c;
  const double A_h = p.g_h - v * v * (p.c_hh / p.c - p.c_h * p.c_h / (p.c * p.c));
  const double A_v = -2.0 * v * p.c_h / p.c;
  const double B_h = p.D_h - v * p.D_hv - v * p.D_h / p.c + v * p.D * p.c_h / (p.c * p.c);
  const double B_v = -v * p.D_vv - p.D / p.c - v * p.D_v / p.c;
  return {m * A + B, m * A_h + B_h, m * A_v + B_v, A};
}

// docs/goddard.md, Eq. G2: dS/dt = S_h v + S_v (u c - D - m g) / m - S_m u = -S / tau.
double singular_mass_flow(const DynamicsPartials& p, const SurfacePoint& s, double v, double m,
                          double tau) {
  const double relax = tau > 0.0 ? s.S / tau : 0.0;
  return (s.S_v * (p.D + m * p.g) / m - s.S_h * v - relax) / (s.S_v * p.c / m - s.S_m);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative tie between the acceleration limit's flow and the bound (Context::full_phase).
constexpr double kFullFlowTie = 1e-12;
// Within this many speed steps dv of a Cd(Mach) kink the partials are one-sided (Context).
constexpr double kKinkReach = 1.5;
// Where an arc leaves a kink, its speed is set this far (relative) to the arc's side.
constexpr double kKinkNudge = 1e-9;
// A state this close to a kink (relative speed) is on it for the checks (Context::arc_surface).
constexpr double kKinkBand = 1e-6;
// fly_structure: a phase starts below the singular surface where S > this m g.
constexpr double kSurfaceBand = 1e-6;
// fly_structure: a phase reaches the max-q limit where q passes it by this much (relative).
constexpr double kLimitBand = 1e-7;

// The problem with its scales: finite-difference steps and the relaxation time.
struct Context {
  const DirectProblem& problem;
  const IndirectSettings& settings;
  double dh = 0, dv = 0, tau = 0;
  double u_max = kInf;  // mass-flow bound
  double q_max = kInf;  // dynamic-pressure limit (Pa)
  double a_max = kInf;  // sensed-acceleration limit (m/s^2)
  mutable int evaluations = 0;

  Context(const DirectProblem& p, const IndirectSettings& s)
      : problem(p),
        settings(s),
        u_max(p.max_mass_flow.value_or(kInf)),
        q_max(p.max_dynamic_pressure_Pa.value_or(kInf)),
        a_max(p.max_acceleration_m_s2.value_or(kInf)) {
    const double c = p.dynamics.exhaust_velocity(p.h_o), g = p.dynamics.gravity(p.h_o);
    dh = s.fd_length * c * c / g;
    dv = s.fd_speed * c;
    tau = s.relaxation * c / g;
  }
  // The first trial step of a phase: 1e-6 of the relaxation time's scale c/g at launch.
  double first_step() const { return 1e-6 * tau / settings.relaxation; }
  // The partials at x; within kKinkReach dv of a kink of Cd(Mach) from x's side of it (the
  // central differences would blend both slopes there).
  DynamicsPartials partials(const AscentState& x) const {
    ++evaluations;
    const double h = x[kAltitude], v = x[kVelocity];
    if (has_kinks()) {
      const double v_k = nearest_kink(h, v).v_k;
      if (std::abs(v - v_k) < kKinkReach * dv)
        return one_sided_partials(h, v_k, v >= v_k ? 1 : -1, v);
    }
    return raw_partials(h, v, dv);
  }
  DynamicsPartials raw_partials(double h, double v, double speed_step) const {
    const AscentDynamics& d = problem.dynamics;
    return d.partials ? d.partials(h, v, dh, speed_step)
                      : partials_by_differences(d, h, v, dh, speed_step);
  }
  // Cd(Mach) kinks (docs/goddard.md, "Cd(Mach) tables"): kink k lies at v_k(h) = M_k a(h).
  bool has_kinks() const { return !problem.dynamics.kink_mach.empty(); }
  // Kinks held on (Mach holds) and jumped across: the unbounded burn after the launch impulse or
  // the boundary arc (the bounded arcs are not joined to holds; under a max-q limit a hold or a
  // jump that passes it fails the checks, check_max_q).
  bool holds_kinks() const { return has_kinks() && !bounded(); }
  double kink_speed(std::size_t k, double h) const {
    return problem.dynamics.kink_mach[k] * problem.dynamics.speed_of_sound(h);
  }
  // The kink nearest (h, v) in Mach number, and its speed v_k(h) (one evaluation of a(h)).
  struct Kink {
    std::size_t k = 0;
    double v_k = 0;
  };
  Kink nearest_kink(double h, double v) const {
    const double a = problem.dynamics.speed_of_sound(h);
    const double mach = v / a;
    const std::vector<double>& rows = problem.dynamics.kink_mach;
    std::size_t best = 0;
    for (std::size_t k = 1; k < rows.size(); ++k) {
      if (std::abs(rows[k] - mach) < std::abs(rows[best] - mach))
        best = k;
    }
    return {best, rows[best] * a};
  }
  // The partials of the side `side` (+1 above, -1 below) of the kink at v_k, at speed v near it:
  // taken at v_1 = v_k + side kKinkReach dv and v_2 = v_k + 2 side kKinkReach dv, where the
  // differences stay on that side, and carried to v along the side's smooth D by Taylor's
  // formula to second order (D_vvv and D_hvv from the two points; exact for a drag cubic in v,
  // as a Cd linear in the Mach number makes it).
  DynamicsPartials one_sided_partials(double h, double v_k, int side, double v) const {
    const double v_1 = v_k + side * kKinkReach * dv;
    const double v_2 = v_1 + side * kKinkReach * dv;
    DynamicsPartials p = raw_partials(h, v_1, dv);
    const DynamicsPartials p_2 = raw_partials(h, v_2, dv);
    const double D_vvv = (p_2.D_vv - p.D_vv) / (v_2 - v_1);
    const double D_hvv = (p_2.D_hv - p.D_hv) / (v_2 - v_1);
    const double e = v - v_1;
    p.D = problem.dynamics.drag(h, v);
    p.D_v += e * p.D_vv + 0.5 * e * e * D_vvv;
    p.D_h += e * p.D_hv + 0.5 * e * e * D_hvv;
    p.D_vv += e * D_vvv;
    p.D_hv += e * D_hvv;
    return p;
  }
  // True where the kink nearest x is a forward one (the slope of D in v jumps up: the surface
  // above it lies below the surface below it), where an arc holds the Mach number.
  bool forward_kink(const AscentState& x) const {
    return kink_surface(x, 1).S < kink_surface(x, -1).S;
  }
  // A speed just above (or below) the kink at v_k, where an arc leaves it (kKinkNudge).
  static double beside_kink(double v_k, bool above) {
    return v_k * (1.0 + (above ? kKinkNudge : -kKinkNudge));
  }
  // The singular surface at (h, v_k(h), m) on the kink nearest x, from the side `side`.
  SurfacePoint kink_surface(const AscentState& x, int side) const {
    const double h = x[kAltitude];
    const double v_k = nearest_kink(h, x[kVelocity]).v_k;
    return singular_surface(one_sided_partials(h, v_k, side, v_k), v_k, x[kMass]);
  }
  // On a Mach hold: the partials of the generalized gradient that keeps the surface at 0 on the
  // kink nearest x, w (below) + (1 - w) (above) with w = S_above / (S_above - S_below)
  // (docs/goddard.md, Eq. G6); w in [0, 1] on a hold that satisfies the conditions.
  DynamicsPartials hold_partials(const AscentState& x) const {
    const double h = x[kAltitude], v = x[kVelocity], m = x[kMass];
    const double v_k = nearest_kink(h, v).v_k;
    const DynamicsPartials lo = one_sided_partials(h, v_k, -1, v),
                           hi = one_sided_partials(h, v_k, 1, v);
    const double s_lo = singular_surface(lo, v, m).S, s_hi = singular_surface(hi, v, m).S;
    const double w = s_hi / (s_hi - s_lo);
    auto mix = [w](double below, double above) { return w * below + (1.0 - w) * above; };
    DynamicsPartials p = hi;
    p.D_v = mix(lo.D_v, hi.D_v);
    p.D_h = mix(lo.D_h, hi.D_h);
    p.D_vv = mix(lo.D_vv, hi.D_vv);
    p.D_hv = mix(lo.D_hv, hi.D_hv);
    return p;
  }
  // The surface at a state of an arc. An arc that ends on a kink ends on it only to within the
  // event's location, possibly just across it: within kKinkBand of a kink, the side nearer to 0
  // (the arc's own, the other lies at least the jump of S away).
  SurfacePoint arc_surface(const AscentState& x) const {
    if (has_kinks()) {
      const double h = x[kAltitude], v = x[kVelocity];
      const double v_k = nearest_kink(h, v).v_k;
      if (std::abs(v - v_k) <= kKinkBand * v_k) {
        const SurfacePoint below = kink_surface(x, -1), above = kink_surface(x, 1);
        return std::abs(below.S) < std::abs(above.S) ? below : above;
      }
    }
    return surface(x);
  }
  // The flow that holds M = M_k on the kink nearest x (docs/goddard.md, Eq. G5):
  // dv/dt = M_k a_h v - (v - v_k) / tau and u c = D + m (g + dv/dt); a_h by central differences
  // at dh / 1000 (a's slope jumps at a standard atmosphere's layers). Not clipped.
  double hold_flow(const LocalConditions& c, const AscentState& x) const {
    const double h = x[kAltitude], v = x[kVelocity];
    const Kink kink = nearest_kink(h, v);
    const auto& a = problem.dynamics.speed_of_sound;
    const double step = 1e-3 * dh;
    const double a_h = (a(h + step) - a(h - step)) / (2.0 * step);
    const double M_k = problem.dynamics.kink_mach[kink.k];
    const double dv_dt = M_k * a_h * v - (v - kink.v_k) / tau;
    return (c.drag_N + x[kMass] * (c.gravity_m_s2 + dv_dt)) / c.exhaust_velocity_m_s;
  }
  SurfacePoint surface(const AscentState& x) const {
    return singular_surface(partials(x), x[kVelocity], x[kMass]);
  }
  // How much more flow the bound (and the acceleration limit) allow than the boundary arc needs
  // at x (< 0: holding q would need more than the bound).
  double boundary_headroom(const AscentState& x) const {
    const LocalConditions c = local_conditions(problem.dynamics, x);
    return full_flow(c.drag_N, c.exhaust_velocity_m_s, x[kMass]) - boundary_flow(c, x);
  }
  // The flow at the acceleration limit, (m a_max + D) / c (sensed acceleration (T - D) / m =
  // a_max), and the largest flow the bound and the limit allow (docs/limits.md §3).
  double acceleration_flow(double D, double c, double m) const { return (m * a_max + D) / c; }
  double full_flow(double D, double c, double m) const {
    return std::min(u_max, acceleration_flow(D, c, m));
  }
  double full_flow(const AscentState& x) const {
    const LocalConditions c = local_conditions(problem.dynamics, x);
    return full_flow(c.drag_N, c.exhaust_velocity_m_s, x[kMass]);
  }
  bool bounded() const { return std::isfinite(u_max) || std::isfinite(a_max); }
  // The bounded phase at x: kMaxAcceleration where the acceleration limit is the tighter one.
  // A tie (a bound of exactly m_o a_max at launch, where D = 0) is the limit's: there the limit's
  // flow falls as the mass does, so the limit is the tighter one from the first instant (on the
  // bound, the switching event would start on its own root and never fire).
  GoddardPhase full_phase(const AscentState& x) const {
    if (!std::isfinite(a_max))
      return GoddardPhase::kBoost;
    const LocalConditions c = local_conditions(problem.dynamics, x);
    return acceleration_flow(c.drag_N, c.exhaust_velocity_m_s, x[kMass]) <=
                   u_max * (1.0 + kFullFlowTie)
               ? GoddardPhase::kMaxAcceleration
               : GoddardPhase::kBoost;
  }
  // The arc's feedback flow, clipped to [0, the full flow].
  double arc_flow(const DynamicsPartials& p, const AscentState& x) const {
    const SurfacePoint s = singular_surface(p, x[kVelocity], x[kMass]);
    return std::clamp(singular_mass_flow(p, s, x[kVelocity], x[kMass], tau), 0.0,
                      full_flow(p.D, p.c, x[kMass]));
  }
  bool limits_q() const { return std::isfinite(q_max); }
  double dynamic_pressure(const AscentState& x) const {
    return 0.5 * problem.dynamics.density(x[kAltitude]) * x[kVelocity] * x[kVelocity];
  }
  // The flow that holds q = q_max on the boundary arc (docs/limits.md §3, Eq. L1):
  // dq/dt = 1/2 rho_h v^3 + rho v dv/dt = -(q - q_max) / tau, so
  // dv/dt = -(rho_h v^2 / (2 rho)) - (q - q_max) / (tau rho v) and u c = D + m (g + dv/dt).
  // Not clipped: the caller compares it with the bound.
  // rho_h by central differences at a step of dh / 1000 (millimetres): the density's slope
  // jumps at the layers of a standard atmosphere, and a wider difference there blends both
  // sides over 2 dh, which lifted q by 2e-5 of the limit across 11 km (measured).
  double boundary_flow(const LocalConditions& c, const AscentState& x) const {
    const double h = x[kAltitude], v = x[kVelocity];
    const auto& rho = problem.dynamics.density;
    const double step = 1e-3 * dh;
    const double r = rho(h), r_h = (rho(h + step) - rho(h - step)) / (2.0 * step);
    const double q = 0.5 * r * v * v;
    const double dv_dt = -r_h * v * v / (2.0 * r) - (q - q_max) / (tau * r * v);
    return std::max(0.0, (c.drag_N + x[kMass] * (c.gravity_m_s2 + dv_dt)) / c.exhaust_velocity_m_s);
  }
};

// The mass flow of a phase at a state.
double phase_flow(const Context& ctx, GoddardPhase phase, const DynamicsPartials& p,
                  const AscentState& x) {
  switch (phase) {
    case GoddardPhase::kBoost:
      return ctx.u_max;
    case GoddardPhase::kArc:
      return ctx.arc_flow(p, x);
    case GoddardPhase::kMaxAcceleration:
      return ctx.acceleration_flow(p.D, p.c, x[kMass]);
    case GoddardPhase::kMaxQ:
      return std::min(ctx.boundary_flow({p.c, std::nan(""), p.D, p.g}, x),
                      ctx.full_flow(p.D, p.c, x[kMass]));
    case GoddardPhase::kMachHold:
      return std::clamp(ctx.hold_flow({p.c, std::nan(""), p.D, p.g}, x), 0.0,
                        ctx.full_flow(p.D, p.c, x[kMass]));
    default:
      return 0.0;
  }
}

AscentState phase_rate(const Context& ctx, GoddardPhase phase, const AscentState& x) {
  if (phase != GoddardPhase::kArc) {
    ++ctx.evaluations;
    const LocalConditions c = local_conditions(ctx.problem.dynamics, x);
    DynamicsPartials p;  // the values only: no phase but the arc needs partials
    p.D = c.drag_N;
    p.c = c.exhaust_velocity_m_s;
    p.g = c.gravity_m_s2;
    return ascent_rate(x, c, constant_mass_flow(phase_flow(ctx, phase, p, x), c));
  }
  const DynamicsPartials p = ctx.partials(x);
  const double u = ctx.arc_flow(p, x);
  return ascent_rate(x, {p.c, std::nan(""), p.D, p.g}, {u * p.c, u});
}

// An event of a phase: the phase ends where f(state) falls to 0 or below.
using Event = std::function<double(const AscentState&, double)>;

// The end of one phase: the state, its time, and which event ended it.
struct PhaseEnd {
  AscentState x;
  double t = 0;
  std::size_t event = 0;
};

void record(const Context& ctx, std::vector<IndirectSample>* samples, GoddardPhase phase, double t,
            const AscentState& x) {
  if (samples == nullptr)
    return;
  const DynamicsPartials p = ctx.partials(x);
  const double u = phase_flow(ctx, phase, p, x);
  samples->push_back({phase, t, x[kAltitude], x[kVelocity], x[kMass], u, u * p.c, 0.0});
}

// Time in the last step where event f crosses 0 (f > 0 at the step's start).
template <class Stepper>
double locate_event(const Stepper& stepper, const Event& f) {
  AscentState x;
  auto at = [&](double t) {
    stepper.calc_state(t, x);
    return f(x, t);
  };
  const double t0 = stepper.previous_time(), t1 = stepper.current_time();
  const double f0 = at(t0), f1 = at(t1);
  if (f1 == 0.0 || f0 <= 0.0 || f1 > 0.0)
    return f0 <= 0.0 ? t0 : t1;
  return solve_bracketed(at, t0, t1, f0, f1).root();
}

// Integrates a phase from (t0, x0) until one of the events fires; every accepted step is
// recorded. An event that is not positive at the start (a switch just taken) is armed only once
// it has been positive. `dt0` is the first trial step.
PhaseEnd run_phase(const Context& ctx, GoddardPhase phase, const AscentState& x0, double t0,
                   double dt0, const std::vector<Event>& events,
                   std::vector<IndirectSample>* samples) {
  // A trial stage that has left the finite states stops the phase here, before the models see
  // it (the atmosphere would report a NaN altitude as out of its range).
  auto rhs = [&](const AscentState& x, AscentState& dxdt, double t) {
    if (!x.allFinite()) {
      throw PhysicsError(
          fmt::format("the {} phase of the optimal program failed at t = {} s (non-finite state)",
                      to_string(phase), t));
    }
    dxdt = phase_rate(ctx, phase, x);
  };
  const double max_dt =
      phase == GoddardPhase::kCoast
          ? coast_max_step(x0[kVelocity], ctx.problem.dynamics.gravity(x0[kAltitude]))
          : 0.0;
  auto stepper = make_ascent_dense_output(ctx.settings.atol, ctx.settings.rtol, max_dt);
  stepper.initialize(x0, t0, dt0);
  record(ctx, samples, phase, t0, x0);
  std::vector<bool> armed;
  armed.reserve(events.size());
  for (const Event& e : events)
    armed.push_back(e(x0, t0) > 0.0);
  for (int steps = 1;; ++steps) {
    stepper.do_step(rhs);
    const AscentState& x = stepper.current_state();
    if (!x.allFinite() || steps > ctx.settings.max_steps) {
      throw PhysicsError(fmt::format("the {} phase of the optimal program failed at t = {} s ({})",
                                     to_string(phase), stepper.current_time(),
                                     x.allFinite() ? "too many steps" : "non-finite state"));
    }
    // The earliest armed event that fired in this step ends the phase.
    PhaseEnd end{x, kInf, events.size()};
    for (std::size_t i = 0; i < events.size(); ++i) {
      const double f = events[i](x, stepper.current_time());
      if (armed[i] && f <= 0.0) {
        const double t = locate_event(stepper, events[i]);
        if (t < end.t)
          end = {x, t, i};
      }
      armed[i] = armed[i] || f > 0.0;
    }
    if (end.event < events.size()) {
      stepper.calc_state(end.t, end.x);
      record(ctx, samples, phase, end.t, end.x);
      return end;
    }
    if (phase != GoddardPhase::kCoast && x[kVelocity] < 0.0) {
      throw PhysicsError(fmt::format(
          "the rocket falls back during the {} phase of the optimal program at t = {} s",
          to_string(phase), stepper.current_time()));
    }
    record(ctx, samples, phase, stepper.current_time(), x);
  }
}

// Where the impulse at t = 0 ends: at v_0 = c ln(m_o / m_1) on the surface, on a Cd(Mach) kink
// to hold it (`kink` >= 0), or with the whole propellant burnt (pure impulse, no surface).
struct ImpulseEnd {
  double v0 = 0;
  bool reaches_surface = true;
  int kink = -1;
};

// The ends of the impulse: where G(v_0) = S(h_o, v_0, m_o exp(-v_0 / c)) changes sign from + to
// -. Without kinks the one root on [0, c ln(m_o / m_r)], or the pure impulse where G stays >= 0.
// With kinks G jumps at each of them, and every change of sign is an extremal's start: a root
// between two kinks, or a kink where G jumps from >= 0 to < 0 (docs/goddard.md, "Cd(Mach)
// tables"); the pure impulse where G ends >= 0.
std::vector<ImpulseEnd> impulse_ends(const Context& ctx) {
  const DirectProblem& p = ctx.problem;
  const double c = p.dynamics.exhaust_velocity(p.h_o);
  auto state = [&](double v0) { return AscentState(p.h_o, v0, p.m_o * std::exp(-v0 / c)); };
  auto G = [&](double v0) { return ctx.surface(state(v0)).S; };
  const double v_max = c * std::log(p.m_o / p.m_r);
  const double g_max = G(v_max);
  if (!ctx.holds_kinks()) {
    if (g_max >= 0.0)
      return {{v_max, false, -1}};
    return {{solve_bracketed(G, 0.0, v_max).root(), true, -1}};
  }
  std::vector<ImpulseEnd> out;
  double lo = 0.0, g_lo = G(0.0);
  for (std::size_t k = 0; k < p.dynamics.kink_mach.size(); ++k) {
    const double v_k = ctx.kink_speed(k, p.h_o);
    if (!(v_k < v_max))
      break;
    const AscentState x_k = state(v_k);
    const double g_below = ctx.kink_surface(x_k, -1).S, g_above = ctx.kink_surface(x_k, 1).S;
    if (g_lo > 0.0 && g_below < 0.0)
      out.push_back({solve_bracketed(G, lo, v_k, g_lo, g_below).root(), true, -1});
    if (g_below >= 0.0 && g_above < 0.0)
      out.push_back({v_k, true, static_cast<int>(k)});
    lo = v_k;
    g_lo = g_above;
  }
  if (g_lo > 0.0 && g_max < 0.0)
    out.push_back({solve_bracketed(G, lo, v_max, g_lo, g_max).root(), true, -1});
  if (g_max >= 0.0)
    out.push_back({v_max, false, -1});
  return out;
}

std::string structure_of(const std::vector<IndirectPhase>& phases) {
  std::string s;
  for (const IndirectPhase& ph : phases) {
    if (!s.empty())
      s += '_';
    s += ph.kind == GoddardPhase::kBoost ? "full_thrust" : to_string(ph.kind);
  }
  return s;
}

}  // namespace

namespace {

// State and costates (h, v, m, lambda_h, lambda_v, lambda_m) for the checks and the junction.
using Augmented = AdjointState;

// A phase at the largest flow allowed (the bound or the acceleration limit).
bool is_full_flow(GoddardPhase p) {
  return p == GoddardPhase::kBoost || p == GoddardPhase::kMaxAcceleration;
}

// The costates on the singular arc at x, scaled to lambda_h = 1 (docs/goddard.md, Eq. G3: from
// H = 0 and the switching function = 0).
Augmented with_arc_costates(const Context& ctx, const AscentState& x) {
  const DynamicsPartials p = ctx.partials(x);
  const double m = x[kMass];
  const double lambda_v = x[kVelocity] / (p.D / m + p.g);
  Augmented y;
  y << x, 1.0, lambda_v, lambda_v * p.c / m;
  return y;
}

// The switching function dH/du and H, both relative to lambda_h v at the arc's start (`scale`;
// lambda_v c / m equals lambda_h v / (D + m g) * c there, of the same order).
struct Conditions {
  double switching = 0, hamiltonian = 0;
};
struct Scales {
  double switching = 1, hamiltonian = 1;
};
// The scales at a state on the arc with its costates (with_arc_costates).
Scales scales_at(const Context& ctx, const Augmented& y) {
  return {y[4] * ctx.problem.dynamics.exhaust_velocity(y[kAltitude]) / y[kMass],
          y[3] * y[kVelocity]};
}
Conditions conditions_at(const Context& ctx, GoddardPhase phase, const Augmented& y,
                         const Scales& scale) {
  const AscentState x = y.head<3>();
  const DynamicsPartials p = ctx.partials(x);
  const double u = phase_flow(ctx, phase, p, x);
  const double m = x[kMass], v = x[kVelocity];
  const double lh = y[3], lv = y[4], lm = y[5];
  const double phi = lv * p.c / m - lm;
  const double a = (u * p.c - p.D) / m - p.g;
  const double H = lh * v + lv * a - lm * u;
  return {phi / scale.switching, H / scale.hamiltonian};
}

// d/dt of the state and the costates under the phase's law (docs/goddard.md, Eq. G4).
Augmented augmented_rate(const Context& ctx, GoddardPhase phase, const Augmented& y) {
  const AscentState x = y.head<3>();
  const DynamicsPartials p =
      phase == GoddardPhase::kMachHold ? ctx.hold_partials(x) : ctx.partials(x);
  const double u = phase_flow(ctx, phase, p, x);
  const double m = x[kMass];
  const double lh = y[3], lv = y[4];
  Augmented dy;
  dy.head<3>() = ascent_rate(x, {p.c, std::nan(""), p.D, p.g}, {u * p.c, u});
  dy[3] = -lv * ((u * p.c_h - p.D_h) / m - p.g_h);
  dy[4] = -lh + lv * p.D_v / m;
  dy[5] = lv * (u * p.c - p.D) / (m * m);
  if (phase == GoddardPhase::kMaxAcceleration) {
    // On the mixed constraint u = u_a(x) = (m a_max + D) / c the costates carry its multiplier,
    // the switching function phi (docs/limits.md §3, Eq. L2): lambda' = -H_x - phi du_a/dx.
    const double phi = lv * p.c / m - y[5];
    dy[3] -= phi * (p.D_h / p.c - u * p.c_h / p.c);
    dy[4] -= phi * p.D_v / p.c;
    dy[5] -= phi * ctx.a_max / p.c;
  }
  return dy;
}

// State and costates over [t0, t1] (t1 < t0 integrates backwards) by the controlled
// Dormand-Prince stepper at the solve's tolerances; `observe(y)` sees every accepted step.
template <class Observe>
Augmented integrate_costates(const Context& ctx, GoddardPhase phase, Augmented y, double t0,
                             double t1, Observe&& observe) {
  if (t1 == t0)
    return y;
  auto rhs = [&](const Augmented& z, Augmented& dz, double) { dz = augmented_rate(ctx, phase, z); };
  boost::numeric::odeint::integrate_adaptive(
      make_adjoint_controlled(ctx.settings.atol, ctx.settings.rtol), rhs, y, t0, t1,
      1e-3 * (t1 - t0), [&](const Augmented& z, double) { observe(z); });
  return y;
}

// Full flow, the largest the bound and the acceleration limit allow, from (t, x) until one of
// `events` fires: phases kBoost (on the bound) and kMaxAcceleration (on the limit, thrust
// m a_max + D), switching where the tighter one changes, each appended to `phases`. The end,
// with the index of the event that fired.
PhaseEnd full_flow_burn(const Context& ctx, AscentState x, double t, double dt0,
                        const std::vector<Event>& events, std::vector<IndirectSample>* samples,
                        std::vector<IndirectPhase>& phases) {
  const auto excess = [&ctx](const AscentState& y) {  // u_a - u_max: > 0 where the bound binds
    const LocalConditions c = local_conditions(ctx.problem.dynamics, y);
    return ctx.acceleration_flow(c.drag_N, c.exhaust_velocity_m_s, y[kMass]) - ctx.u_max;
  };
  const bool both = std::isfinite(ctx.u_max) && std::isfinite(ctx.a_max);
  GoddardPhase kind = ctx.full_phase(x);
  for (int switches = 0;; ++switches) {
    std::vector<Event> all = events;
    if (both) {
      const double sign = kind == GoddardPhase::kBoost ? 1.0 : -1.0;
      all.emplace_back([excess, sign](const AscentState& y, double) { return sign * excess(y); });
    }
    PhaseEnd e = run_phase(ctx, kind, x, t, dt0, all, samples);
    phases.push_back({kind, t, e.t, x, e.x});
    x = e.x;
    t = e.t;
    if (e.event < events.size())
      return e;
    if (switches > 16) {
      throw PhysicsError(fmt::format(
          "full thrust switches between the bound and the acceleration limit more than 16 times "
          "before t = {} s",
          t));
    }
    kind = kind == GoddardPhase::kBoost ? GoddardPhase::kMaxAcceleration : GoddardPhase::kBoost;
  }
}

// The arc from (t_1, x_1) under a bound: where it is left (t_e) for full flow to burnout.
class ArcExit {
 public:
  ArcExit(const Context& ctx, const AscentState& x_1, double t_1)
      : ctx_(ctx), x_1_(x_1), t_1_(t_1), dt0_(ctx.first_step()) {}

  //! Flies the arc until burnout or the bound (keeping its steps): event 0 burnout, 1 bound.
  PhaseEnd fly_to_bound() {
    const Context& ctx = ctx_;
    const Event below_bound = [&ctx](const AscentState& y, double) {
      const DynamicsPartials p = ctx.partials(y);
      const SurfacePoint s = singular_surface(p, y[kVelocity], y[kMass]);
      return ctx.full_flow(p.D, p.c, y[kMass]) -
             singular_mass_flow(p, s, y[kVelocity], y[kMass], ctx.tau);
    };
    return run_phase(ctx_, GoddardPhase::kArc, x_1_, t_1_, dt0_, {burnt_out(), below_bound},
                     &steps_);
  }
  //! The exit: the root in [t_1, t_hit] of the switching function at burnout, or an end of
  //! the interval where it keeps one sign (at once: full flow throughout; at t_hit).
  double search(double t_hit) const {
    auto f = [this](double te) { return switching_at_burnout(te); };
    const double f_lo = f(t_1_), f_hi = f(t_hit);
    if (bracket_problem(t_1_, t_hit, f_lo, f_hi))
      return f_hi < 0.0 ? t_1_ : t_hit;
    return solve_bracketed(f, t_1_, t_hit, f_lo, f_hi).root();
  }
  //! Arc until t_e, then full flow to burnout, recording phases and samples: the end state.
  PhaseEnd burn(double t_e, std::vector<IndirectSample>* samples,
                std::vector<IndirectPhase>& phases) const {
    PhaseEnd e{x_1_, t_1_, 1};
    if (t_e > t_1_) {
      e = run_phase(ctx_, GoddardPhase::kArc, x_1_, t_1_, dt0_, {burnt_out(), until(t_e)}, samples);
      phases.push_back({GoddardPhase::kArc, t_1_, e.t, x_1_, e.x});
      if (e.event == 0)
        return e;
    }
    return full_flow_burn(ctx_, e.x, e.t, dt0_, {burnt_out()}, samples, phases);
  }

 private:
  Event burnt_out() const {
    return [m_r = ctx_.problem.m_r](const AscentState& y, double) { return y[kMass] - m_r; };
  }
  static Event until(double te) {
    return [te](const AscentState&, double tt) { return te - tt; };
  }
  // The state where the arc is left at te (te <= t_1: at once), integrated from the last kept
  // step of fly_to_bound before te.
  PhaseEnd exit_state(double te) const {
    if (te <= t_1_)
      return {x_1_, t_1_, 0};
    const auto at = std::lower_bound(steps_.begin(), steps_.end(), te,
                                     [](const IndirectSample& s, double tt) { return s.t < tt; });
    if (at != steps_.end() && at->t == te)
      return {AscentState(at->h, at->v, at->m), te, 1};
    const IndirectSample& from = *std::prev(at);
    return run_phase(ctx_, GoddardPhase::kArc, AscentState(from.h, from.v, from.m), from.t, dt0_,
                     {burnt_out(), until(te)}, nullptr);
  }
  // The switching function at burnout after an arc exit at te (0 at the junction).
  double switching_at_burnout(double te) const {
    const PhaseEnd exit = exit_state(te);
    std::vector<IndirectPhase> to_burnout;
    full_flow_burn(ctx_, exit.x, exit.t, dt0_, {burnt_out()}, nullptr, to_burnout);
    const Augmented y0 = with_arc_costates(ctx_, exit.x);
    Augmented y = y0;
    for (const IndirectPhase& ph : to_burnout) {
      y.head<3>() = ph.x_start;
      y = integrate_costates(ctx_, ph.kind, y, ph.t_start, ph.t_end, [](const Augmented&) {});
    }
    return conditions_at(ctx_, to_burnout.back().kind, y, scales_at(ctx_, y0)).switching;
  }

  const Context& ctx_;
  AscentState x_1_;
  double t_1_, dt0_;
  std::vector<IndirectSample> steps_;
};

// The jump across backward kink k from x on the arc below it (docs/goddard.md, Eq. G7): an
// impulse at constant h to the surface above the kink (before the next kink), and the
// Hamiltonian after it relative to lambda_h v at x. Through an impulse lambda_v and the
// switching function stay, and lambda_h grows by lambda_v c_h ln(m_2 / m_1); H = 0 before it
// (Eq. G3), so the arc jumps where H after it is 0 too. Empty where no such surface is in reach.
struct Jump {
  AscentState to = AscentState::Zero();
  double hamiltonian = 0;
};
std::optional<Jump> jump_across(const Context& ctx, const AscentState& x, std::size_t k) {
  const double h = x[kAltitude], v_1 = x[kVelocity], m_1 = x[kMass];
  const DynamicsPartials p_1 = ctx.partials(x);
  auto state = [&](double v) { return AscentState(h, v, m_1 * std::exp(-(v - v_1) / p_1.c)); };
  const double v_k = ctx.kink_speed(k, h);
  const double v_max = v_1 + p_1.c * std::log(m_1 / ctx.problem.m_r);
  const std::vector<double>& kinks = ctx.problem.dynamics.kink_mach;
  const double v_next = k + 1 < kinks.size() ? ctx.kink_speed(k + 1, h) : kInf;
  if (!(v_k < v_max))
    return std::nullopt;
  const double v_hi = std::min(v_max, v_next);
  const double g_lo = ctx.kink_surface(state(v_k), 1).S;
  const double g_hi =
      v_hi == v_max ? ctx.surface(state(v_hi)).S : ctx.kink_surface(state(v_hi), -1).S;
  if (!(g_lo > 0.0 && g_hi < 0.0))
    return std::nullopt;
  auto G = [&](double v) { return ctx.surface(state(v)).S; };
  const AscentState x_2 = state(solve_bracketed(G, v_k, v_hi, g_lo, g_hi).root());
  const DynamicsPartials p_2 = ctx.partials(x_2);
  const double lambda_v = v_1 / (p_1.D / m_1 + p_1.g);
  const double lambda_h = 1.0 + lambda_v * p_1.c_h * std::log(x_2[kMass] / m_1);
  const double H = lambda_h * x_2[kVelocity] - lambda_v * (p_2.D / x_2[kMass] + p_2.g);
  return Jump{x_2, H / v_1};
}

// The backward kink just above an arc at x (the next kink up, if the slope of D falls there).
std::optional<std::size_t> backward_kink_above(const Context& ctx, const AscentState& x) {
  const std::vector<double>& kinks = ctx.problem.dynamics.kink_mach;
  for (std::size_t k = 0; k < kinks.size(); ++k) {
    const double v_k = ctx.kink_speed(k, x[kAltitude]);
    if (v_k > x[kVelocity]) {
      AscentState at = x;
      at[kVelocity] = v_k;
      if (ctx.kink_surface(at, 1).S > ctx.kink_surface(at, -1).S)
        return k;
      return std::nullopt;
    }
  }
  return std::nullopt;
}

// The unbounded burn from the surface or a kink (`kink` >= 0: held from the start) to burnout
// across the kinks of Cd(Mach) (docs/goddard.md, "Cd(Mach) tables"): the arc until its speed
// reaches a kink. On a forward kink (S above it < S below it: the slope of D in v jumps up) the
// Mach number is held (kMachHold) until the surface of one side reaches the kink (S above = 0:
// the arc above it; S below = 0: the arc below), then the arc again. Below a backward kink the
// arc jumps onto the surface above it where Eq. G7 holds (jump_across); an arc that reaches a
// backward kink without jumping crosses it on the arc, and the checks say what fails.
void burn_across_kinks(const Context& ctx, IndirectResult& r, AscentState& x, double& t, int kink,
                       std::vector<IndirectSample>* samples) {
  const double m_r = ctx.problem.m_r;
  const double dt0 = ctx.first_step();
  const Event burnt_out = [m_r](const AscentState& y, double) { return y[kMass] - m_r; };
  GoddardPhase phase = kink >= 0 ? GoddardPhase::kMachHold : GoddardPhase::kArc;
  for (int switches = 0;; ++switches) {
    std::vector<Event> events = {burnt_out};
    const std::size_t kink_events = ctx.problem.dynamics.kink_mach.size();
    std::optional<std::size_t> backward;
    if (phase == GoddardPhase::kArc) {
      for (std::size_t k = 0; k < kink_events; ++k) {
        const double side = x[kVelocity] >= ctx.kink_speed(k, x[kAltitude]) ? 1.0 : -1.0;
        events.emplace_back([&ctx, k, side](const AscentState& y, double) {
          return side * (y[kVelocity] - ctx.kink_speed(k, y[kAltitude]));
        });
      }
      // Below a backward kink: the jump where the Hamiltonian after it is 0 (Eq. G7).
      backward = backward_kink_above(ctx, x);
      if (backward) {
        events.emplace_back([&ctx, k = *backward](const AscentState& y, double) {
          const std::optional<Jump> j = jump_across(ctx, y, k);
          return j ? -j->hamiltonian : 1.0;
        });
      }
    } else {
      events.emplace_back(
          [&ctx](const AscentState& y, double) { return -ctx.kink_surface(y, 1).S; });
      events.emplace_back(
          [&ctx](const AscentState& y, double) { return ctx.kink_surface(y, -1).S; });
    }
    const PhaseEnd e = run_phase(ctx, phase, x, t, dt0, events, samples);
    r.phases.push_back({phase, t, e.t, x, e.x});
    x = e.x;
    t = e.t;
    if (e.event == 0)
      return;
    if (switches > 32) {
      throw PhysicsError(fmt::format(
          "the optimal program switches between arcs and Mach holds more than 32 times before "
          "t = {} s",
          t));
    }
    if (phase == GoddardPhase::kArc && backward && e.event == 1 + kink_events) {
      const std::optional<Jump> jump = jump_across(ctx, x, *backward);
      if (!jump)
        throw PhysicsError(
            fmt::format("the jump across a Cd(Mach) kink at t = {} s has no end", t));
      const AscentState to = jump->to;
      r.phases.push_back({GoddardPhase::kImpulse, t, t, x, to});
      if (samples) {
        samples->push_back({GoddardPhase::kImpulse, t, x[kAltitude], x[kVelocity], x[kMass], 0.0,
                            0.0, x[kMass] - to[kMass]});
      }
      x = to;
      continue;
    }
    const double v_k = ctx.nearest_kink(x[kAltitude], x[kVelocity]).v_k;
    if (phase == GoddardPhase::kMachHold) {  // onto the arc above (event 1) or below (event 2)
      x[kVelocity] = Context::beside_kink(v_k, e.event == 1);
      phase = GoddardPhase::kArc;
    } else if (ctx.forward_kink(x)) {  // held
      x[kVelocity] = v_k;
      phase = GoddardPhase::kMachHold;
    } else {  // a backward kink: the arc goes on across it
      x[kVelocity] = Context::beside_kink(v_k, x[kVelocity] > r.phases.back().x_start[kVelocity]);
    }
  }
}

// The burn from the surface (the boost's end or the impulse) to burnout. The arc runs to
// burnout unless its flow would exceed the bound first; then the arc ends earlier, at the exit
// where the switching function returns to 0 at burnout (docs/goddard.md, "General models",
// bounded arcs), and full flow follows to burnout.
void burn_along_surface(const Context& ctx, IndirectResult& r, AscentState& x, double& t, int kink,
                        std::vector<IndirectSample>* samples) {
  const double m_r = ctx.problem.m_r;
  if (ctx.holds_kinks()) {
    burn_across_kinks(ctx, r, x, t, kink, samples);
    return;
  }
  if (!ctx.bounded()) {  // unbounded: the arc runs to burnout
    const Event burnt_out = [m_r](const AscentState& y, double) { return y[kMass] - m_r; };
    const PhaseEnd arc =
        run_phase(ctx, GoddardPhase::kArc, x, t, ctx.first_step(), {burnt_out}, samples);
    r.phases.push_back({GoddardPhase::kArc, t, arc.t, x, arc.x});
    x = arc.x;
    t = arc.t;
    return;
  }
  ArcExit exit(ctx, x, t);
  const PhaseEnd arc = exit.fly_to_bound();
  double t_e = 2.0 * arc.t + 1.0;  // no exit: the arc reaches burnout
  if (ctx.settings.arc_exit_time) {
    t_e = *ctx.settings.arc_exit_time;
    r.arc_exit_time = t_e;
  } else if (arc.event == 1) {
    t_e = exit.search(arc.t);
    r.arc_exit_time = t_e;
  }
  const PhaseEnd end = exit.burn(t_e, samples, r.phases);
  x = end.x;
  t = end.t;
}

// Thrust and mass flow of the arc's feedback law at x.
std::pair<double, double> arc_flow_and_thrust(const Context& ctx, const AscentState& x) {
  const DynamicsPartials p = ctx.partials(x);
  const double u = ctx.arc_flow(p, x);
  return {u, u * p.c};
}

bool is_arc(const IndirectPhase& p) {
  return p.kind == GoddardPhase::kArc;
}

// Joins consecutive phases of one kind (a boost continued past a zero-length arc).
void merge_phases(std::vector<IndirectPhase>& phases) {
  std::vector<IndirectPhase> out;
  for (const IndirectPhase& p : phases) {
    if (!out.empty() && out.back().kind == p.kind) {
      out.back().t_end = p.t_end;
      out.back().x_end = p.x_end;
    } else {
      out.push_back(p);
    }
  }
  phases = std::move(out);
}

}  // namespace

namespace {

// The impulse at t = 0: onto the surface, or onto the limit speed v_l = sqrt(2 q_max /
// rho(h_o)) where the surface lies beyond it (`on_limit`). True when the surface was reached.
bool impulse_phase(const Context& ctx, const ImpulseEnd& end, IndirectResult& r, AscentState& x,
                   bool& on_limit, std::vector<IndirectSample>* samples) {
  const DirectProblem& problem = ctx.problem;
  const bool reaches_surface = end.reaches_surface;
  const double c_o = problem.dynamics.exhaust_velocity(problem.h_o);
  x = reaches_surface ? AscentState(problem.h_o, end.v0, problem.m_o * std::exp(-end.v0 / c_o))
                      : AscentState(problem.h_o, end.v0, problem.m_r);
  on_limit = ctx.limits_q() && ctx.dynamic_pressure(x) > ctx.q_max;
  if (on_limit) {
    const double v_l = std::sqrt(2.0 * ctx.q_max / problem.dynamics.density(problem.h_o));
    const double c = problem.dynamics.exhaust_velocity(problem.h_o);
    x = AscentState(problem.h_o, v_l, problem.m_o * std::exp(-v_l / c));
  }
  r.impulse_mass = problem.m_o - x[kMass];
  r.phases.push_back(
      {GoddardPhase::kImpulse, 0.0, 0.0, AscentState(problem.h_o, 0.0, problem.m_o), x});
  if (samples) {
    samples->push_back(
        {GoddardPhase::kImpulse, 0.0, problem.h_o, 0.0, problem.m_o, 0.0, 0.0, r.impulse_mass});
  }
  return reaches_surface;
}

// The burn's start (docs/limits.md §3): the impulse (unbounded flow) or full flow, and under a
// max-q limit the boundary arcs q = q_max it meets: full flow until the singular surface
// (S = 0), burnout or the limit; the boundary arc until the surface, burnout or where holding
// q needs more than the bound (full flow again, q then falls below the limit). True when the
// singular arc follows, false at burnout.
bool boost(const Context& ctx, const ImpulseEnd& end, IndirectResult& r, AscentState& x, double& t,
           double dt0, std::vector<IndirectSample>* samples) {
  const double m_r = ctx.problem.m_r;
  GoddardPhase phase = GoddardPhase::kBoost;
  if (!ctx.bounded()) {
    bool on_limit = false;
    const bool reaches_surface = impulse_phase(ctx, end, r, x, on_limit, samples);
    if (!on_limit)
      return reaches_surface;
    phase = GoddardPhase::kMaxQ;
  }
  const Event on_surface = [&ctx](const AscentState& y, double) { return ctx.surface(y).S; };
  const Event burnt_out = [m_r](const AscentState& y, double) { return y[kMass] - m_r; };
  const Event below_limit = [&ctx](const AscentState& y, double) {
    return ctx.q_max - ctx.dynamic_pressure(y);
  };
  const Event within_bound = [&ctx](const AscentState& y, double) {
    return ctx.boundary_headroom(y);
  };
  for (int switches = 0;; ++switches) {
    std::vector<Event> events = {on_surface, burnt_out};
    if (phase == GoddardPhase::kBoost && ctx.limits_q())
      events.push_back(below_limit);
    if (phase == GoddardPhase::kMaxQ && ctx.bounded())
      events.push_back(within_bound);
    PhaseEnd e;
    if (phase == GoddardPhase::kBoost) {
      e = full_flow_burn(ctx, x, t, dt0, events, samples, r.phases);
    } else {
      e = run_phase(ctx, phase, x, t, dt0, events, samples);
      r.phases.push_back({phase, t, e.t, x, e.x});
    }
    x = e.x;
    t = e.t;
    if (e.event < 2)
      return e.event == 0;
    if (switches > 16) {
      throw PhysicsError(fmt::format(
          "the optimal program switches between full thrust and the max-q limit more than 16 "
          "times before t = {} s",
          t));
    }
    phase = phase == GoddardPhase::kBoost ? GoddardPhase::kMaxQ : GoddardPhase::kBoost;
  }
}

}  // namespace

namespace {

// The burn's summary from its phases (boost end, arc flows) and the coast from burnout (x at
// t) to the apogee: the program's flight.
void finish_flight(const Context& ctx, IndirectResult& r, AscentState x, double t,
                   std::vector<IndirectSample>* samples) {
  const DirectProblem& problem = ctx.problem;
  const double dt0 = ctx.first_step();
  const Event apogee = [](const AscentState& y, double) { return y[kVelocity]; };
  r.boost_end = r.phases.front().x_end;
  r.boost_end_time = r.phases.front().t_end;
  const auto first_arc = std::find_if(r.phases.begin(), r.phases.end(), is_arc);
  r.has_arc = first_arc != r.phases.end();
  if (r.has_arc) {
    std::tie(r.arc_mass_flow_start, r.arc_thrust_start) =
        arc_flow_and_thrust(ctx, first_arc->x_start);
    const auto last_arc = std::find_if(r.phases.rbegin(), r.phases.rend(), is_arc);
    std::tie(r.arc_mass_flow_end, r.arc_thrust_end) = arc_flow_and_thrust(ctx, last_arc->x_end);
  }
  x[kMass] = problem.m_r;
  r.flight.burn_time_s = t;
  r.flight.burnout_velocity_m_s = x[kVelocity];
  r.flight.burnout_altitude_m = x[kAltitude];
  r.flight.propellant_kg = problem.m_o - problem.m_r;
  const PhaseEnd top = run_phase(ctx, GoddardPhase::kCoast, x, t, dt0, {apogee}, samples);
  r.phases.push_back({GoddardPhase::kCoast, t, top.t, x, top.x});
  r.flight.coast_time_s = top.t - t;
  r.flight.apogee_m = top.x[kAltitude];
  if (samples)
    samples->back().v = 0.0;  // the event: v(t_a) = 0
  r.structure = structure_of(r.phases);
}

// The program from one end of the impulse (unbounded) or from full flow at launch (bounded),
// without the checks.
IndirectResult fly_from(const Context& ctx, const ImpulseEnd& start,
                        std::vector<IndirectSample>* samples) {
  const DirectProblem& problem = ctx.problem;
  const double dt0 = ctx.first_step();
  IndirectResult r;
  AscentState x(problem.h_o, 0.0, problem.m_o);
  double t = 0.0;
  if (boost(ctx, start, r, x, t, dt0, samples)) {
    burn_along_surface(ctx, r, x, t, start.kink, samples);
    merge_phases(r.phases);
  }
  finish_flight(ctx, r, x, t, samples);
  return r;
}

// True where x lies below the singular surface by more than kSurfaceBand m g (full flow wanted).
bool below_surface(const Context& ctx, const AscentState& x) {
  return ctx.surface(x).S > kSurfaceBand * x[kMass] * ctx.problem.dynamics.gravity(x[kAltitude]);
}

// The event of the first Cd(Mach) kink the speed crosses from x, on whichever side of each x is.
Event kink_crossing(const Context& ctx, const AscentState& x) {
  std::vector<std::pair<std::size_t, double>> kinks;  // each kink and the side x is on
  for (std::size_t k = 0; k < ctx.problem.dynamics.kink_mach.size(); ++k)
    kinks.emplace_back(k, x[kVelocity] >= ctx.kink_speed(k, x[kAltitude]) ? 1.0 : -1.0);
  return [&ctx, kinks](const AscentState& y, double) {
    double f = kInf;
    for (const auto& [k, side] : kinks)
      f = std::min(f, side * (y[kVelocity] - ctx.kink_speed(k, y[kAltitude])));
    return f;
  };
}

// Where a structure's phase `from` ends early because the state reached the start of the next
// phase `to` (x: the state at the phase's start): the first Cd(Mach) kink its speed crosses
// (before a Mach hold), the surface of either side of the kink (a hold before the arc), the
// singular surface (full flow or a boundary arc before the arc, without kinks). Entering the
// next phase sooner would start it off its manifold, and the apogee would peak in a corner at
// the crossing; later, its time is the same flight (the apogee is flat in it).
std::optional<Event> entry_event(const Context& ctx, GoddardPhase from, GoddardPhase to,
                                 const AscentState& x) {
  if (to == GoddardPhase::kArc && from == GoddardPhase::kMachHold) {
    return [&ctx](const AscentState& y, double) {
      return std::min(-ctx.kink_surface(y, 1).S, ctx.kink_surface(y, -1).S);
    };
  }
  if (to == GoddardPhase::kMachHold && from != GoddardPhase::kImpulse)
    return kink_crossing(ctx, x);
  if (to == GoddardPhase::kArc && from != GoddardPhase::kImpulse) {
    // Not from full flow that leaves an arc (on S = 0), nor across Cd(Mach) kinks, where S
    // jumps: it would fire on a kink, where a hold, not the arc, follows.
    if (ctx.has_kinks() || !below_surface(ctx, x))
      return std::nullopt;
    return [&ctx](const AscentState& y, double) { return ctx.surface(y).S; };
  }
  return std::nullopt;
}

// The phases a structure may name, and the problems they need.
void check_structure(const Context& ctx, const ProgramStructure& s) {
  if (s.phases.empty() || s.parameters.size() + 1 != s.phases.size())
    throw std::invalid_argument("fly_structure: one parameter for each phase but the last");
  for (std::size_t i = 0; i < s.phases.size(); ++i) {
    const GoddardPhase kind = s.phases[i];
    const bool known = kind == GoddardPhase::kImpulse || kind == GoddardPhase::kBoost ||
                       kind == GoddardPhase::kArc || kind == GoddardPhase::kMaxQ ||
                       kind == GoddardPhase::kMachHold;
    if (!known || (kind == GoddardPhase::kImpulse && ctx.bounded()) ||
        (kind == GoddardPhase::kBoost && !ctx.bounded()) ||
        (kind == GoddardPhase::kMaxQ && !ctx.limits_q()) ||
        (kind == GoddardPhase::kMachHold && !ctx.has_kinks())) {
      throw std::invalid_argument(
          fmt::format("fly_structure: phase {} ({}) does not fit the problem", i, to_string(kind)));
    }
    if (i < s.parameters.size() && !(s.parameters[i] >= 0.0 && std::isfinite(s.parameters[i])))
      throw std::invalid_argument(fmt::format("fly_structure: parameter {} must be >= 0", i));
  }
}

// An impulse of a structure at (t, x): the speed grows by dv at constant h (the launch impulse
// at t = 0 from rest, a jump across a Cd(Mach) kink later), burning m (1 - exp(-dv / c(h))); at
// most the propellant left, and under a max-q limit at most onto the limit speed.
void structure_impulse(const Context& ctx, double dv, double t, IndirectResult& r, AscentState& x,
                       std::vector<IndirectSample>* samples) {
  const DirectProblem& problem = ctx.problem;
  const double h = x[kAltitude];
  const double c = problem.dynamics.exhaust_velocity(h);
  dv = std::min(dv, c * std::log(x[kMass] / problem.m_r));
  if (ctx.limits_q())
    dv = std::min(
        dv, std::max(0.0, std::sqrt(2.0 * ctx.q_max / problem.dynamics.density(h)) - x[kVelocity]));
  const AscentState from = x;
  x = AscentState(h, from[kVelocity] + dv, std::max(problem.m_r, from[kMass] * std::exp(-dv / c)));
  if (t == 0.0)
    r.impulse_mass = problem.m_o - x[kMass];
  r.phases.push_back({GoddardPhase::kImpulse, t, t, from, x});
  if (samples) {
    samples->push_back({GoddardPhase::kImpulse, t, h, from[kVelocity], from[kMass], 0.0, 0.0,
                        from[kMass] - x[kMass]});
  }
}

}  // namespace

namespace {

// The events that end phase i of a structure started at (t, x): burnout (0), then, unless it
// is the last phase, its time (1) and the next flown phase's start (entry_event).
std::vector<Event> structure_events(const Context& ctx, const ProgramStructure& s, std::size_t i,
                                    double t, const AscentState& x) {
  std::vector<Event> events;
  events.emplace_back(
      [m_r = ctx.problem.m_r](const AscentState& y, double) { return y[kMass] - m_r; });
  if (i + 1 < s.phases.size()) {
    events.emplace_back(
        [t_end = t + s.parameters[i]](const AscentState&, double tt) { return t_end - tt; });
    std::size_t next = i + 1;  // the next phase that is flown (of some time, or the last)
    while (next + 1 < s.phases.size() && s.parameters[next] == 0.0)
      ++next;
    if (std::optional<Event> e = entry_event(ctx, s.phases[i], s.phases[next], x))
      events.push_back(std::move(*e));
  }
  return events;
}

// Under a max-q limit, the flows at x of a structure's phase `kind` (its own law), of the
// boundary arc and of full flow.
struct LimitFlows {
  double own = 0, boundary = 0, full = 0;
};
LimitFlows limit_flows(const Context& ctx, GoddardPhase kind, const AscentState& x) {
  const LocalConditions c = local_conditions(ctx.problem.dynamics, x);
  const double full = ctx.full_flow(c.drag_N, c.exhaust_velocity_m_s, x[kMass]);
  const double own =
      kind == GoddardPhase::kBoost ? full : phase_flow(ctx, kind, ctx.partials(x), x);
  return {own, ctx.boundary_flow(c, x), full};
}

// What a structure's phase flies at x under a max-q limit: its own law below the limit, or on
// it where that flow would not lift q; else the boundary arc where the bound lets it hold q,
// or full flow (and q falls).
GoddardPhase law_at(const Context& ctx, GoddardPhase kind, const AscentState& x) {
  if (!ctx.limits_q() || kind == GoddardPhase::kMaxQ ||
      ctx.dynamic_pressure(x) < ctx.q_max * (1.0 - kLimitBand))
    return kind;
  const LimitFlows f = limit_flows(ctx, kind, x);
  if (f.own <= f.boundary)
    return kind;
  return f.boundary <= f.full ? GoddardPhase::kMaxQ : GoddardPhase::kBoost;
}

// How a structure's phase changes its law inside its time (fly_structure_phase): onto the
// max-q limit (kOntoLimit), off it where the bound cannot hold q (kBoundOff) or the phase's own
// law flies below it (kOwnBelow); an arc onto a Cd(Mach) kink (kKink: held where the slope of
// D rises, crossed where it falls), a hold off it onto the arc above (kAbove) or below
// (kBelow), as solve_indirect's burn_across_kinks.
enum class Switch { kOntoLimit, kBoundOff, kOwnBelow, kKink, kAbove, kBelow };
struct Trigger {
  Event event;
  Switch to;
};

Event onto_limit(const Context& ctx) {
  return [&ctx](const AscentState& y, double) {
    return ctx.q_max * (1.0 + kLimitBand) - ctx.dynamic_pressure(y);
  };
}

// The switches out of `law` for a phase of kind `kind` at x.
std::vector<Trigger> phase_triggers(const Context& ctx, GoddardPhase kind, GoddardPhase law,
                                    const AscentState& x) {
  std::vector<Trigger> out;
  if (law == GoddardPhase::kMaxQ) {
    if (ctx.bounded()) {
      out.push_back({[&ctx](const AscentState& y, double) { return ctx.boundary_headroom(y); },
                     Switch::kBoundOff});
    }
    if (kind != GoddardPhase::kMaxQ) {
      out.push_back({[&ctx, kind](const AscentState& y, double) {
                       const LimitFlows f = limit_flows(ctx, kind, y);
                       return f.own - f.boundary;
                     },
                     Switch::kOwnBelow});
    }
    return out;
  }
  if (ctx.limits_q())
    out.push_back({onto_limit(ctx), Switch::kOntoLimit});
  if (kind == GoddardPhase::kArc && law == GoddardPhase::kArc && ctx.has_kinks())
    out.push_back({kink_crossing(ctx, x), Switch::kKink});
  if (kind == GoddardPhase::kArc && law == GoddardPhase::kMachHold) {
    out.push_back({[&ctx](const AscentState& y, double) { return -ctx.kink_surface(y, 1).S; },
                   Switch::kAbove});
    out.push_back({[&ctx](const AscentState& y, double) { return ctx.kink_surface(y, -1).S; },
                   Switch::kBelow});
  }
  return out;
}

// The law after switch `to` at x (the law's stretch started at `from`); a kink's speed is set
// on the kink (a hold) or just across it (kKinkNudge).
GoddardPhase switch_law(const Context& ctx, GoddardPhase kind, Switch to, const AscentState& from,
                        AscentState& x) {
  const double v_k = ctx.has_kinks() ? ctx.nearest_kink(x[kAltitude], x[kVelocity]).v_k : 0.0;
  switch (to) {
    case Switch::kOntoLimit:
      return law_at(ctx, kind, x);  // hold it, fly on, or full flow
    case Switch::kBoundOff:
      return GoddardPhase::kBoost;
    case Switch::kOwnBelow:
      return kind;
    case Switch::kKink:
      if (ctx.forward_kink(x)) {  // held
        x[kVelocity] = v_k;
        return GoddardPhase::kMachHold;
      }
      x[kVelocity] = Context::beside_kink(v_k, x[kVelocity] > from[kVelocity]);
      return GoddardPhase::kArc;
    case Switch::kAbove:
    case Switch::kBelow:
      x[kVelocity] = Context::beside_kink(v_k, to == Switch::kAbove);
      return GoddardPhase::kArc;
  }
  return kind;
}

// Flies one phase of a structure from (t, x) until one of `events` fires (structure_events):
// an arc that starts below the surface reaches it at full flow first (its law would approach
// it over the relaxation time instead; not across kinks, as in entry_event). Under a max-q
// limit, full flow, the arc or a hold that reaches it holds it (the boundary arc) for the rest
// of the phase's time, and where holding q needs more than the bound, full flow follows until q is
// on the limit again (as the boost of solve_indirect): every structure flies within the limit.
PhaseEnd fly_structure_phase(const Context& ctx, GoddardPhase kind,
                             const std::vector<Event>& events, const AscentState& x, double t,
                             std::vector<IndirectSample>* samples,
                             std::vector<IndirectPhase>& phases) {
  const double dt0 = ctx.first_step();
  const std::size_t own = events.size();  // the structure's events; the switches follow
  PhaseEnd e{x, t, own};
  if (kind == GoddardPhase::kArc && ctx.bounded() && !ctx.has_kinks() && below_surface(ctx, x)) {
    std::vector<Event> to_surface = events;
    to_surface.emplace_back([&ctx](const AscentState& y, double) { return ctx.surface(y).S; });
    if (ctx.limits_q())
      to_surface.push_back(onto_limit(ctx));
    e = full_flow_burn(ctx, x, t, dt0, to_surface, samples, phases);
    if (e.event < own)
      return e;  // burnout, the phase's time, or the next phase's start before the surface
  }
  GoddardPhase law = law_at(ctx, kind, e.x);
  for (int switches = 0;; ++switches) {
    std::vector<Trigger> triggers = phase_triggers(ctx, kind, law, e.x);
    std::vector<Event> all = events;
    for (const Trigger& w : triggers)
      all.push_back(w.event);
    const PhaseEnd start = e;
    if (law == GoddardPhase::kBoost) {
      e = full_flow_burn(ctx, start.x, start.t, dt0, all, samples, phases);
    } else {
      e = run_phase(ctx, law, start.x, start.t, dt0, all, samples);
      phases.push_back({law, start.t, e.t, start.x, e.x});
    }
    if (e.event < own)
      return e;
    if (switches > 32) {
      throw PhysicsError(fmt::format(
          "a phase of the structure switches between its law, the max-q limit and Mach holds "
          "more than 32 times before t = {} s",
          e.t));
    }
    law = switch_law(ctx, kind, triggers[e.event - own].to, start.x, e.x);
  }
}

}  // namespace

IndirectResult fly_structure(const DirectProblem& problem, const IndirectSettings& settings,
                             const ProgramStructure& structure,
                             std::vector<IndirectSample>* samples) {
  check_problem(problem);
  const Context ctx(problem, settings);
  check_structure(ctx, structure);
  IndirectResult r;
  AscentState x(problem.h_o, 0.0, problem.m_o);
  double t = 0.0;
  for (std::size_t i = 0; i < structure.phases.size(); ++i) {
    const GoddardPhase kind = structure.phases[i];
    const bool last = i + 1 == structure.phases.size();
    if (!last && structure.parameters[i] == 0.0)
      continue;  // a phase of no time, or an impulse of no speed
    if (kind == GoddardPhase::kImpulse) {
      structure_impulse(ctx, last ? kInf : structure.parameters[i], t, r, x, samples);
      if (x[kMass] <= problem.m_r)
        break;
      continue;
    }
    const PhaseEnd e = fly_structure_phase(ctx, kind, structure_events(ctx, structure, i, t, x), x,
                                           t, samples, r.phases);
    x = e.x;
    t = e.t;
    if (e.event == 0)
      break;  // burnout: the later phases are not flown
  }
  if (x[kMass] > problem.m_r * (1.0 + 1e-12))
    throw PhysicsError("fly_structure: the structure's last phase ends before burnout");
  merge_phases(r.phases);
  finish_flight(ctx, r, x, t, samples);
  r.rhs_evaluations = ctx.evaluations;
  return r;
}

IndirectResult solve_indirect(const DirectProblem& problem, const IndirectSettings& settings,
                              std::vector<IndirectSample>* samples) {
  check_problem(problem);
  if (problem.max_dynamic_pressure_Pa && !problem.dynamics.density) {
    throw std::invalid_argument("solve_indirect: a max-q limit needs dynamics.density");
  }
  if (!problem.dynamics.kink_mach.empty() && !problem.dynamics.speed_of_sound) {
    throw std::invalid_argument("solve_indirect: kinks of Cd(Mach) need dynamics.speed_of_sound");
  }
  const Context ctx(problem, settings);
  // Each end of the impulse starts an extremal (several only across Cd(Mach) kinks): the
  // highest apogee is the optimum; a start whose flight fails is passed over while another
  // flies.
  const std::vector<ImpulseEnd> starts =
      ctx.bounded() ? std::vector<ImpulseEnd>{ImpulseEnd{}} : impulse_ends(ctx);
  std::optional<IndirectResult> best;
  std::vector<IndirectSample> best_samples, trial_samples;
  for (const ImpulseEnd& start : starts) {
    trial_samples.clear();
    IndirectResult r;
    try {
      r = fly_from(ctx, start, samples != nullptr ? &trial_samples : nullptr);
    } catch (const PhysicsError&) {
      if (starts.size() == 1 || (&start == &starts.back() && !best))
        throw;
      continue;
    }
    if (!best || r.flight.apogee_m > best->flight.apogee_m) {
      best = std::move(r);
      best_samples.swap(trial_samples);
    }
  }
  IndirectResult r = std::move(*best);
  if (samples != nullptr)
    samples->insert(samples->end(), best_samples.begin(), best_samples.end());
  r.rhs_evaluations = ctx.evaluations;
  if (settings.check)
    r.checks = check_optimality(problem, r, settings);
  return r;
}

std::vector<DirectSegment> indirect_warm_start(const DirectProblem& problem,
                                               const IndirectSettings& settings,
                                               const IndirectResult& result, int segments) {
  if (segments < 2)
    throw std::invalid_argument("indirect_warm_start: segments must be >= 2");
  IndirectSettings again = settings;
  again.arc_exit_time = result.arc_exit_time;
  again.check = false;
  std::vector<IndirectSample> samples;
  solve_indirect(problem, again, &samples);
  auto mass_at = [&](double t) {
    const auto after = std::find_if(samples.begin(), samples.end(),
                                    [t](const IndirectSample& s) { return s.t >= t; });
    if (after == samples.end())
      return problem.m_r;
    if (after == samples.begin() || after->t <= std::prev(after)->t)
      return after->m;
    const IndirectSample &a = *std::prev(after), &b = *after;
    return a.m + (b.m - a.m) * (t - a.t) / (b.t - a.t);
  };
  const double t_r = result.flight.burn_time_s, t_tiny = 1e-4 * t_r;
  std::vector<DirectSegment> out;
  if (result.impulse_mass > 0.0)
    out.push_back({t_tiny, result.impulse_mass / t_tiny});
  const int rest = segments - static_cast<int>(out.size());
  double m_prev = problem.m_o - result.impulse_mass;
  for (int i = 1; i <= rest; ++i) {
    const double m_i = i == rest ? problem.m_r : mass_at(t_r * i / rest);
    out.push_back({t_r / rest, (m_prev - m_i) / (t_r / rest)});
    m_prev = m_i;
  }
  return out;
}

}  // namespace apogee

namespace apogee {
namespace {

// The extremes of the conditions over one phase, accumulated into `c`.
void observe_phase(const Context& ctx, GoddardPhase phase, const Augmented& y, bool after_arc,
                   const Scales& scale, OptimalityChecks& c) {
  const Conditions k = conditions_at(ctx, phase, y, scale);
  c.max_hamiltonian = std::max(c.max_hamiltonian, std::abs(k.hamiltonian));
  if (phase == GoddardPhase::kArc) {
    const AscentState x = y.head<3>();
    const DynamicsPartials p = ctx.partials(x);
    const SurfacePoint s = ctx.arc_surface(x);
    c.max_arc_switching = std::max(c.max_arc_switching, std::abs(k.switching));
    c.max_surface_residual = std::max(c.max_surface_residual, std::abs(s.S) / (x[kMass] * p.g));
    c.min_legendre_clebsch =
        std::min(c.min_legendre_clebsch, -(s.S_v * p.c / x[kMass] - s.S_m) / p.g);
  } else if (phase == GoddardPhase::kMachHold) {
    const AscentState x = y.head<3>();
    const double h = x[kAltitude];
    const double v_k = ctx.nearest_kink(h, x[kVelocity]).v_k;
    const double outside = std::max({0.0, -ctx.kink_surface(x, -1).S, ctx.kink_surface(x, 1).S});
    c.max_arc_switching = std::max(c.max_arc_switching, std::abs(k.switching));
    c.max_mach_hold_residual =
        std::max({c.max_mach_hold_residual, std::abs(x[kVelocity] - v_k) / v_k,
                  outside / (x[kMass] * ctx.problem.dynamics.gravity(h))});
  } else if (is_full_flow(phase)) {
    c.min_boost_switching = std::min(c.min_boost_switching, k.switching);
  } else if (phase == GoddardPhase::kCoast && after_arc) {
    c.max_coast_switching = std::max(c.max_coast_switching, k.switching);
  }
}

// The costates carried through an impulse from x_1 to x_2 at constant h (docs/goddard.md,
// Eq. G7): lambda_v and the switching function stay, lambda_h grows by lambda_v c_h ln(m_2/m_1).
Augmented across_impulse(const Context& ctx, const Augmented& y, const AscentState& x_1,
                         const AscentState& x_2) {
  const DynamicsPartials p = ctx.partials(x_1);
  const double lambda_v = y[4];
  const double phi = lambda_v * p.c / x_1[kMass] - y[5];
  Augmented z;
  z << x_2, y[3] + lambda_v * p.c_h * std::log(x_2[kMass] / x_1[kMass]), lambda_v,
      lambda_v * p.c / x_2[kMass] - phi;
  return z;
}

// The first condition that fails, in words, or nothing.
std::string first_failure(const OptimalityChecks& c, bool has_arc, double tol) {
  if (c.max_surface_residual > tol)
    return fmt::format("surface residual {:.3g} on the singular arc", c.max_surface_residual);
  if (c.max_mach_hold_residual > tol)
    return fmt::format("Mach hold off its kink or outside the kink's two slopes by {:.3g}",
                       c.max_mach_hold_residual);
  if (has_arc && !(c.min_legendre_clebsch > 0.0))
    return fmt::format("generalized Legendre-Clebsch condition fails ({:.3g})",
                       c.min_legendre_clebsch);
  if (c.max_arc_switching > tol)
    return fmt::format("switching function {:.3g} on the singular arc", c.max_arc_switching);
  if (c.min_boost_switching < -tol)
    return fmt::format("switching function {:.3g} < 0 at full thrust", c.min_boost_switching);
  if (c.max_coast_switching > tol)
    return fmt::format("switching function {:.3g} > 0 on the coast", c.max_coast_switching);
  if (c.max_hamiltonian > tol)
    return fmt::format("Hamiltonian {:.3g}, not 0", c.max_hamiltonian);
  if (c.max_dynamic_pressure_excess > tol)
    return fmt::format("dynamic pressure {:.3g} above the limit (relative)",
                       c.max_dynamic_pressure_excess);
  if (c.max_boundary_residual > tol)
    return fmt::format("dynamic pressure off the limit by {:.3g} on the max-q arc",
                       c.max_boundary_residual);
  if (c.apogee_costate > tol)
    return fmt::format("costate lambda_v {:.3g} at the apogee, not 0", c.apogee_costate);
  return {};
}

// Without an arc (full flow or an impulse, then the coast): the costates from the apogee
// (lambda_h = 1, lambda_v = 0) backwards; at burnout lambda_m makes the switching function 0
// (H continuous); it must be <= 0 on the coast and >= 0 at full flow.
void check_without_arc(const Context& ctx, const IndirectResult& result, OptimalityChecks& c) {
  const IndirectPhase& coast = result.phases.back();
  Augmented y;
  y << coast.x_end, 1.0, 0.0, 0.0;
  const double c_r = ctx.problem.dynamics.exhaust_velocity(coast.x_start[kAltitude]);
  // The scales at burnout: lambda_v c / m and lambda_h v there (from a first pass).
  Augmented at_burnout = integrate_costates(ctx, GoddardPhase::kCoast, y, coast.t_end,
                                            coast.t_start, [](const Augmented&) {});
  const Scales scale{std::abs(at_burnout[4]) * c_r / ctx.problem.m_r,
                     at_burnout[3] * coast.x_start[kVelocity]};
  const double lambda_m_shift = at_burnout[4] * c_r / ctx.problem.m_r - at_burnout[5];
  y[5] = lambda_m_shift;  // lambda_m' does not involve lambda_m: a constant shift
  at_burnout = integrate_costates(
      ctx, GoddardPhase::kCoast, y, coast.t_end, coast.t_start,
      [&](const Augmented& z) { observe_phase(ctx, GoddardPhase::kCoast, z, true, scale, c); });
  // Back through the full-thrust phases before burnout (a boundary arc ends the checks: the
  // state constraint's multiplier changes the costates there).
  for (auto ph = result.phases.rbegin() + 1;
       ph != result.phases.rend() && ph->kind != GoddardPhase::kMaxQ; ++ph) {
    if (is_full_flow(ph->kind)) {
      at_burnout.head<3>() = ph->x_end;
      at_burnout = integrate_costates(
          ctx, ph->kind, at_burnout, ph->t_end, ph->t_start,
          [&](const Augmented& z) { observe_phase(ctx, ph->kind, z, false, scale, c); });
    }
  }
}

// The dynamic-pressure limit along the whole flight, each phase re-flown from its start: the
// largest excess (q - q_max) / q_max and, on boundary arcs, the largest |q - q_max| / q_max.
void check_max_q(const Context& ctx, const IndirectResult& result, OptimalityChecks& c) {
  for (const IndirectPhase& ph : result.phases) {
    if (ph.kind == GoddardPhase::kImpulse)
      continue;
    auto observe = [&](const Augmented& y) {
      const double excess = ctx.dynamic_pressure(y.head<3>()) / ctx.q_max - 1.0;
      c.max_dynamic_pressure_excess = std::max(c.max_dynamic_pressure_excess, excess);
      if (ph.kind == GoddardPhase::kMaxQ)
        c.max_boundary_residual = std::max(c.max_boundary_residual, std::abs(excess));
    };
    Augmented y;
    y << ph.x_start, 1.0, 0.0, 0.0;
    observe(y);
    integrate_costates(ctx, ph.kind, y, ph.t_start, ph.t_end, observe);
  }
}

}  // namespace

OptimalityChecks check_optimality(const DirectProblem& problem, const IndirectResult& result,
                                  const IndirectSettings& settings) {
  const Context ctx(problem, settings);
  OptimalityChecks c;
  c.min_legendre_clebsch = result.has_arc ? kInf : 0.0;
  const auto first_arc =
      std::find_if(result.phases.begin(), result.phases.end(), [](const IndirectPhase& p) {
        return p.kind == GoddardPhase::kArc || p.kind == GoddardPhase::kMachHold;
      });
  if (ctx.limits_q())
    check_max_q(ctx, result, c);
  if (first_arc == result.phases.end()) {
    check_without_arc(ctx, result, c);
    c.failure = first_failure(c, result.has_arc, settings.condition_tolerance);
    c.satisfied = c.failure.empty();
    return c;
  }
  const Augmented at_arc = with_arc_costates(ctx, first_arc->x_start);
  const Scales scale = scales_at(ctx, at_arc);
  // Backwards through the boost just before the arc (bounded thrust; not past a boundary arc).
  Augmented back = at_arc;
  for (auto ph = std::make_reverse_iterator(first_arc);
       ph != result.phases.rend() && is_full_flow(ph->kind); ++ph) {
    back.head<3>() = ph->x_end;
    back = integrate_costates(ctx, ph->kind, back, ph->t_end, ph->t_start, [&](const Augmented& y) {
      observe_phase(ctx, ph->kind, y, false, scale, c);
    });
  }
  // Forwards from the arc's start, the state reset to the solution's at each phase start.
  Augmented y = at_arc;
  double lambda_v_burnout = 0.0;
  for (auto ph = first_arc; ph != result.phases.end(); ++ph) {
    if (ph->kind == GoddardPhase::kImpulse) {  // a jump across a kink (Eq. G7)
      y = across_impulse(ctx, y, ph->x_start, ph->x_end);
      continue;
    }
    y.head<3>() = ph->x_start;
    if (ph->kind == GoddardPhase::kCoast)
      lambda_v_burnout = std::abs(y[4]);
    observe_phase(ctx, ph->kind, y, true, scale, c);
    y = integrate_costates(ctx, ph->kind, y, ph->t_start, ph->t_end, [&](const Augmented& z) {
      observe_phase(ctx, ph->kind, z, true, scale, c);
    });
  }
  c.apogee_costate = lambda_v_burnout > 0.0 ? std::abs(y[4]) / lambda_v_burnout : 0.0;
  c.failure = first_failure(c, result.has_arc, settings.condition_tolerance);
  c.satisfied = c.failure.empty();
  return c;
}

}  // namespace apogee

// Goddard's problem for the paper's model (goddard.hpp, docs/theory/goddard.md): the singular
// surface and arc, the boost (an impulse or full thrust), the solution and its samples.

#include "apogee/paper/goddard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/core/scalar_search.hpp"
#include "apogee/models/ascent_steppers.hpp"
#include "apogee/models/liftoff.hpp"
#include "apogee/paper/coast.hpp"

namespace apogee {

double goddard_surface_residual(const PaperModel& model, double v, double m) {
  return m * model.g - model.K * v * v * (1.0 + v / model.v_j);
}

double goddard_surface_mass(const PaperModel& model, double v) {
  return model.K * v * v * (1.0 + v / model.v_j) / model.g;
}

double goddard_surface_velocity(const PaperModel& model, double m) {
  if (model.K == 0.0) {
    return std::numeric_limits<double>::infinity();
  }
  // K v^2 (1 + v/c) = m g is increasing in v > 0, and K v^2 <= m g on the root.
  const double c = model.v_j;
  const double hi = std::sqrt(m * model.g / model.K);
  const auto f = [&](double v) { return goddard_surface_residual(model, v, m); };
  const ScalarRoot root = find_root_bracketed(f, 0.0, hi);
  if (!root.found) {
    throw PhysicsError(fmt::format(
        "the speed on the singular surface m g = K v^2 (1 + v/v_j) at mass {} was not found: {}",
        quantity_text(m, "kg"), root.message));
  }
  double v = root.x;
  for (int i = 0; i < 2; ++i) {  // Newton polish to round-off: dS/dv = -K v (2 + 3 v/c)
    const double d = -model.K * v * (2.0 + 3.0 * v / c);
    if (d != 0.0) {
      v -= f(v) / d;
    }
  }
  return v;
}

double goddard_arc_thrust(const PaperModel& model, double v) {
  const double c = model.v_j;
  return model.K * v * v * (2.0 * c + 3.0 * v) * (2.0 * c + v) /
         (2.0 * c * c + 4.0 * c * v + v * v);
}

double goddard_arc_acceleration(const PaperModel& model, double v) {
  const double c = model.v_j;
  return -model.g * v * (2.0 * c + v) / (2.0 * c * c + 4.0 * c * v + v * v);
}

GoddardArc::GoddardArc(const PaperModel& model, double t_1, double v_1, double h_1)
    : model_(model), t_1_(t_1), v_1_(v_1), h_1_(h_1) {}

double GoddardArc::time_at_velocity(double v) const {
  const double c = model_.v_j;
  return t_1_ + ((v_1_ - v) + c * std::log(v_1_ / v) + c * std::log1p((v_1_ - v) / (2.0 * c + v))) /
                    model_.g;
}

double GoddardArc::altitude_at_velocity(double v) const {
  const double c = model_.v_j;
  return h_1_ + (0.5 * (v_1_ - v) * (v_1_ + v) + 2.0 * c * (v_1_ - v) -
                 2.0 * c * c * std::log1p((v_1_ - v) / (2.0 * c + v))) /
                    model_.g;
}

double GoddardArc::velocity_at_time(double t, double guess) const {
  if (t <= t_1_) {
    return v_1_;
  }
  // t(v) decreases from t_1 at v_1 to +inf as v -> 0; bracket [v_1 e^{-g(t-t_1)/c}/e, v_1].
  const double c = model_.v_j;
  const auto f = [&](double v) { return time_at_velocity(v) - t; };
  double lo = v_1_ * std::exp(-model_.g * (t - t_1_) / c - 1.0);
  while (f(lo) < 0.0) {
    lo *= 0.5;
  }
  // dt/dv = -(1 + c/v + c/(2c + v)) / g.
  const auto slope = [&](double v) { return -(1.0 + c / v + c / (2.0 * c + v)) / model_.g; };
  // Newton safeguarded by the bracket (Boost.Math newton_raphson_iterate: a step leaving the
  // bracket is replaced by bisection), from the caller's guess (e.g. an Euler step from the
  // previous sample).
  std::uintmax_t iterations = kRootMaxIterations;
  const double start = guess > lo && guess < v_1_ ? guess : 0.5 * (lo + v_1_);
  double v = boost::math::tools::newton_raphson_iterate(
      [&](double x) { return std::make_pair(f(x), slope(x)); }, start, lo, v_1_, kRootBits,
      iterations);
  v -= f(v) / slope(v);  // a last Newton step: round-off
  return v;
}

const char* to_string(GoddardStructure s) {
  switch (s) {
    case GoddardStructure::kImpulse:
      return "impulse";
    case GoddardStructure::kImpulseArc:
      return "impulse + singular arc";
    case GoddardStructure::kFullThrust:
      return "full thrust";
    case GoddardStructure::kFullThrustArc:
      return "full thrust + singular arc";
  }
  return "?";
}

const char* to_string(GoddardPhase p) {
  switch (p) {
    case GoddardPhase::kImpulse:
      return "impulse";
    case GoddardPhase::kBoost:
      return "boost";
    case GoddardPhase::kArc:
      return "arc";
    case GoddardPhase::kCoast:
      return "coast";
    case GoddardPhase::kBurn:
      return "burn";
    case GoddardPhase::kMaxQ:
      return "max_q";
    case GoddardPhase::kMaxAcceleration:
      return "max_acceleration";
    case GoddardPhase::kMachHold:
      return "mach_hold";
  }
  return "?";
}

namespace {

// Full-thrust boost: RK4 (odeint) on the one equation of motion of the paper's model at the
// constant thrust T. The mass is linear in t, m(t) = m_o - (T / c) t, and is set to that exact
// value after each step.
struct FullThrustBoost {
  const PaperModel& model;
  double T;
  double mass(double t) const { return model.m_o - T / model.v_j * t; }
  AscentState step(double t, const AscentState& s, double dt) const {
    const auto rhs = ascent_ode(model, [thrust = T](const AscentState&, const LocalConditions& c) {
      return constant_thrust(thrust, c);
    });
    AscentState out;
    AscentRk4().do_step(rhs, s, t, out, dt);
    out[kMass] = mass(t + dt);
    return out;
  }
};

void validate(const PaperModel& model, std::optional<double> max_thrust) {
  if (!(model.m_o > model.m_r && model.m_r > 0.0 && model.v_j > 0.0 && model.K >= 0.0 &&
        model.g > 0.0 && std::isfinite(model.m_o) && std::isfinite(model.K))) {
    throw PhysicsError(fmt::format(
        "Goddard problem needs m_o > m_r > 0, v_j > 0, K >= 0, g > 0 (m_o {}, m_r {}, v_j {}, K "
        "{}, g {})",
        value_text(model.m_o), value_text(model.m_r), value_text(model.v_j), value_text(model.K),
        value_text(model.g)));
  }
  if (max_thrust) {
    check_liftoff(*max_thrust, model.m_o * model.g, "the maximum thrust");
  }
}

// Unbounded thrust: the impulse from rest. Returns false when it exhausts the propellant
// before the surface (r is then complete), true when r.boost_end is the start of the arc.
bool impulse_boost(const PaperModel& model, GoddardResult& r) {
  // Impulse from rest to v_0 = c ln(m_o/m_1), landing on the surface:
  // G(v_0) = m_o g e^{-v_0/c} - K v_0^2 (1 + v_0/c) = 0, G decreasing from m_o g > 0.
  const double c = model.v_j;
  const double v_ideal = c * std::log(model.m_o / model.m_r);
  const auto G = [&](double v0) {
    return goddard_surface_residual(model, v0, model.m_o * std::exp(-v0 / c));
  };
  if (model.K == 0.0 || G(v_ideal) >= 0.0) {
    r.structure = GoddardStructure::kImpulse;
    r.boost_end = {0.0, v_ideal, model.m_r, 0.0};
    r.impulse_mass = model.m_o - model.m_r;
    r.burnout = {0.0, v_ideal, 0.0};
    r.trajectory = with_coast(model, r.burnout);
    return false;
  }
  const ScalarRoot root = find_root_bracketed(G, 0.0, v_ideal);
  if (!root.found) {
    throw PhysicsError(fmt::format("Goddard impulse: {}", root.message));
  }
  // The arc starts exactly on the surface; m_1 is the surface mass at v_0, consistent with
  // the impulse to within the root tolerance (~1e-15 relative).
  const double v0 = root.x;
  const double m1 = goddard_surface_mass(model, v0);
  r.structure = GoddardStructure::kImpulseArc;
  r.boost_end = {0.0, v0, m1, 0.0};
  r.impulse_mass = model.m_o - m1;
  return true;
}

// Thrust T_max from rest until the surface is met (true; r.boost_end is the start of the arc)
// or the propellant runs out (false; r is then complete).
bool full_thrust_boost(const PaperModel& model, double max_thrust, const GoddardSettings& settings,
                       GoddardResult& r) {
  const FullThrustBoost boost{model, max_thrust};
  const double t_burn = (model.m_o - model.m_r) * model.v_j / max_thrust;
  const int n = std::max(1, settings.boost_steps);
  const double dt = t_burn / n;
  AscentState s(0.0, 0.0, model.m_o);
  double t = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t_next = (i + 1 == n) ? t_burn : (i + 1) * dt;
    const double h_step = t_next - t;
    const AscentState next = boost.step(t, s, h_step);
    if (goddard_surface_residual(model, next[kVelocity], next[kMass]) <= 0.0) {
      const auto F = [&](double tau) {
        const AscentState x = boost.step(t, s, tau);
        return goddard_surface_residual(model, x[kVelocity], x[kMass]);
      };
      const ScalarRoot root = find_root_bracketed(F, 0.0, h_step);
      const double tau = root.found ? root.x : h_step;
      s = boost.step(t, s, tau);
      t += tau;
      const double m1 = boost.mass(t);
      // Snap the velocity onto the surface (a ~1e-13 relative move) so the arc is exact.
      r.structure = GoddardStructure::kFullThrustArc;
      r.boost_end = {t, goddard_surface_velocity(model, m1), m1, s[kAltitude]};
      return true;
    }
    s = next;
    t = t_next;
  }
  r.structure = GoddardStructure::kFullThrust;
  r.boost_end = {t_burn, s[kVelocity], model.m_r, s[kAltitude]};
  r.burnout = {t_burn, s[kVelocity], s[kAltitude]};
  r.trajectory = with_coast(model, r.burnout);
  return false;
}

}  // namespace

GoddardResult solve_goddard(const PaperModel& model, std::optional<double> max_thrust,
                            const GoddardSettings& settings) {
  validate(model, max_thrust);
  GoddardResult r;
  r.max_thrust = max_thrust;
  r.settings = settings;
  const bool arc_follows =
      max_thrust ? full_thrust_boost(model, *max_thrust, settings, r) : impulse_boost(model, r);
  if (!arc_follows) {
    return r;
  }
  // Singular arc from the boost end to m = m_r.
  const GoddardArc arc(model, r.boost_end.t, r.boost_end.v, r.boost_end.h);
  const double v_r = std::min(goddard_surface_velocity(model, model.m_r), r.boost_end.v);
  r.has_arc = true;
  r.arc_thrust_start = goddard_arc_thrust(model, r.boost_end.v);
  r.arc_thrust_end = goddard_arc_thrust(model, v_r);
  if (max_thrust && r.arc_thrust_start > *max_thrust * (1.0 + 1e-9)) {
    // Cannot happen: the full-thrust flight crosses the surface only where T_max >= T_s.
    throw PhysicsError(fmt::format("Goddard: singular-arc thrust {} exceeds T_max {} N",
                                   quantity_text(r.arc_thrust_start, "N"), *max_thrust));
  }
  r.burnout = {arc.time_at_velocity(v_r), v_r, arc.altitude_at_velocity(v_r)};
  r.trajectory = with_coast(model, r.burnout);
  return r;
}

namespace {

// The full-thrust boost resampled at n + 1 equal times up to its end b (RK4 steps no longer
// than the solver's).
void sample_boost(const PaperModel& model, const GoddardResult& result, int n,
                  std::vector<GoddardSample>& out) {
  const double T = *result.max_thrust;
  const double c = model.v_j;
  const GoddardState& b = result.boost_end;
  const FullThrustBoost boost{model, T};
  const double t_burn = (model.m_o - model.m_r) * c / T;
  const double dt_max = t_burn / std::max(1, result.settings.boost_steps);
  AscentState st(0.0, 0.0, model.m_o);
  for (int i = 0; i <= n; ++i) {
    const double t_i = b.t * i / n;
    if (i > 0) {
      const double t_prev = b.t * (i - 1) / n;
      const int sub = std::max(1, static_cast<int>(std::ceil((t_i - t_prev) / dt_max)));
      const double h_sub = (t_i - t_prev) / sub;
      for (int k = 0; k < sub; ++k) {
        st = boost.step(t_prev + k * h_sub, st, h_sub);
      }
    }
    GoddardSample s;
    s.t = t_i;
    s.m = i == n ? b.m : boost.mass(t_i);
    s.thrust = T;
    s.mass_flow = T / c;
    s.v = i == n ? b.v : st[kVelocity];
    s.h = i == n ? b.h : st[kAltitude];
    s.phase = GoddardPhase::kBoost;
    out.push_back(s);
  }
}

// The singular arc at n + 1 equal times: v from t by inverting the closed form.
void sample_arc(const PaperModel& model, const GoddardResult& result, int n,
                std::vector<GoddardSample>& out) {
  const GoddardState& b = result.boost_end;
  const GoddardArc arc(model, b.t, b.v, b.h);
  const double t_r = result.burnout.t_r;
  double v_previous = b.v;
  const double dt = (t_r - b.t) / n;
  for (int i = 0; i <= n; ++i) {
    const double t_i = i == n ? t_r : b.t + (t_r - b.t) * i / n;  // the last one at burnout
    // Inside the arc, Newton starts from one Euler step past the previous sample (error
    // O(dt^2), a step less than from the previous sample itself).
    const auto inside = [&] {
      return arc.velocity_at_time(t_i,
                                  v_previous + dt * goddard_arc_acceleration(model, v_previous));
    };
    const double v = i == 0 ? b.v : (i == n ? result.burnout.v_r : inside());
    v_previous = v;
    GoddardSample s;
    s.t = t_i;
    s.v = v;
    s.m = i == n ? model.m_r : arc.mass_at_velocity(v);
    s.h = i == n ? result.burnout.h_r : arc.altitude_at_velocity(v);
    s.thrust = goddard_arc_thrust(model, v);
    s.mass_flow = s.thrust / model.v_j;
    s.phase = GoddardPhase::kArc;
    out.push_back(s);
  }
}

// The coast (Eqs. 14-16) at n equal times after burnout, the last at the apogee.
void sample_coast(const PaperModel& model, const GoddardResult& result, int n,
                  std::vector<GoddardSample>& out) {
  const Coast coast(model.k_r(), model.g, result.burnout.v_r);
  const double tau_a = coast.time_to_apogee();
  for (int i = 1; i <= n; ++i) {
    const double tau = tau_a * i / n;
    GoddardSample s;
    s.t = result.burnout.t_r + tau;
    s.m = model.m_r;
    s.v = i == n ? 0.0 : coast.velocity(tau);
    s.h = result.burnout.h_r + (i == n ? coast.height() : coast.height_at(tau));
    s.phase = GoddardPhase::kCoast;
    out.push_back(s);
  }
}

}  // namespace

std::vector<GoddardSample> sample_goddard(const PaperModel& model, const GoddardResult& result,
                                          int points_per_phase, bool include_coast) {
  if (points_per_phase < 2) {
    throw std::invalid_argument("sample_goddard: points_per_phase must be >= 2");
  }
  const int n = points_per_phase - 1;
  std::vector<GoddardSample> out;
  if (!result.max_thrust) {
    GoddardSample s;
    s.t = 0.0;
    s.m = model.m_o;
    s.impulse_mass = result.impulse_mass;
    s.phase = GoddardPhase::kImpulse;
    out.push_back(s);
  } else {
    sample_boost(model, result, n, out);
  }
  if (result.has_arc) {
    sample_arc(model, result, n, out);
  } else if (!result.max_thrust) {
    GoddardSample s;  // the state right after the pure impulse: the coast starts at t = 0
    s.t = 0.0;
    s.m = model.m_r;
    s.v = result.burnout.v_r;
    s.phase = GoddardPhase::kCoast;
    out.push_back(s);
  }
  if (include_coast) {
    sample_coast(model, result, n, out);
  }
  return out;
}

}  // namespace apogee

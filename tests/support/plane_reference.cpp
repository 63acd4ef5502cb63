// Test support: the reference integration of the flight in the pitch plane
// (tests/support/plane_reference.hpp; the model of docs/theory/plane.md, whose section numbers
// the comments cite).
#include "plane_reference.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "apogee/io/motor_file.hpp"
#include "apogee/models/us1976.hpp"

namespace apogee::testing_support {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// The state (x, z, V_x, V_z, theta, omega, m) of plane.md section 3; the rail and the point mass
// use the same vector (theta = E, omega = 0 held).
using State = std::array<double, 7>;
enum : std::size_t { kX, kZ, kVx, kVz, kTheta, kOmega, kMass };

// The burn as thrust rows, T linear between them, mdot = T / c; no thrust after the last row.
// A constant flow is two rows of equal thrust mdot c (section 5).
struct Burn {
  std::vector<double> t, thrust;
  std::vector<double> impulse;  // the integral of T from 0 to each row
  double c = 0;                 // exhaust velocity (m/s)
  double k2 = 0;                // k^2 of the propellant's cylinder (m^2), section 3

  std::size_t segments() const { return t.size() - 1; }
  double end_s() const { return t.back(); }
  // T on the row interval `seg` (< segments()), its line extended to the ends.
  double thrust_in(std::size_t seg, double time) const {
    const double slope = (thrust[seg + 1] - thrust[seg]) / (t[seg + 1] - t[seg]);
    return thrust[seg] + slope * (time - t[seg]);
  }
  // The propellant burnt by `time` on interval `seg` (kg): the exact integral of T over c.
  double burnt_kg(std::size_t seg, double time) const {
    const double tau = time - t[seg];
    return (impulse[seg] + 0.5 * (thrust[seg] + thrust_in(seg, time)) * tau) / c;
  }
};

double cylinder_k2(double diameter_m, double length_m) {
  return diameter_m * diameter_m / 16.0 + length_m * length_m / 12.0;  // section 3
}

void fill_impulse(Burn& b) {
  b.impulse.assign(1, 0.0);
  for (std::size_t i = 0; i + 1 < b.t.size(); ++i)
    b.impulse.push_back(b.impulse.back() +
                        0.5 * (b.thrust[i] + b.thrust[i + 1]) * (b.t[i + 1] - b.t[i]));
}

Burn burn_of(const PlaneMotorCurve& motor) {
  if (motor.time_s.size() < 2 || motor.time_s.size() != motor.thrust_N.size() ||
      !(motor.time_scale > 0.0) || !(motor.propellant_mass_kg > 0.0))
    throw std::invalid_argument("plane reference: a motor needs 2 rows, s > 0 and m_p > 0");
  Burn b;
  if (motor.time_s.front() > 0.0) {
    b.t.push_back(0.0);
    b.thrust.push_back(0.0);
  }
  for (std::size_t i = 0; i < motor.time_s.size(); ++i) {
    b.t.push_back(motor.time_scale * motor.time_s[i]);  // T_s(t) = T(t / s) / s
    b.thrust.push_back(motor.thrust_N[i] / motor.time_scale);
  }
  fill_impulse(b);
  b.c = b.impulse.back() / motor.propellant_mass_kg;
  b.k2 = cylinder_k2(motor.diameter_m, motor.length_m);
  return b;
}

Burn burn_of(const PlaneConstantFlow& flow) {
  if (!(flow.mass_flow_kg_s > 0.0 && flow.exhaust_velocity_m_s > 0.0 &&
        flow.propellant_mass_kg > 0.0))
    throw std::invalid_argument("plane reference: a constant flow needs mdot, c and m_p > 0");
  Burn b;
  const double thrust = flow.mass_flow_kg_s * flow.exhaust_velocity_m_s;
  b.t = {0.0, flow.propellant_mass_kg / flow.mass_flow_kg_s};
  b.thrust = {thrust, thrust};
  fill_impulse(b);
  b.c = flow.exhaust_velocity_m_s;
  b.k2 = cylinder_k2(flow.diameter_m, flow.length_m);
  return b;
}

// Everything the right-hand side needs, fixed for a flight.
struct Model {
  const PlaneReferenceInput& in;
  Burn burn;
  double area_m2, cos_e, sin_e;
  double m_o, m_r;
  double x_cp_m;                  // -static margin d (section 3)
  std::vector<double> wind_rows;  // the wind table's altitudes above the site (kinks of W(z))
};

Model model_of(const PlaneReferenceInput& in) {
  const PlaneRocket& r = in.rocket;
  if (!in.atmosphere || !in.gravity || !(r.diameter_m > 0.0) || !(r.dry_mass_kg > 0.0) ||
      !(in.launch.elevation_deg > 0.0 && in.launch.elevation_deg <= 90.0) ||
      !(in.launch.rail_length_m >= 0.0) || (!r.point_mass && !(r.pitch_inertia_kg_m2 > 0.0)))
    throw std::invalid_argument("plane reference: a malformed rocket, launch or air");
  Model m{in, std::visit([](const auto& b) { return burn_of(b); }, in.burn), 0, 0, 0, 0, 0, 0, {}};
  const double e = in.launch.elevation_deg * kRadPerDeg;
  m.area_m2 = std::numbers::pi * r.diameter_m * r.diameter_m / 4.0;
  m.cos_e = in.launch.elevation_deg == 90.0 ? 0.0 : std::cos(e);  // straight up: exactly
  m.sin_e = std::sin(e);
  const double propellant = m.burn.impulse.back() / m.burn.c;
  if (const auto* motor = std::get_if<PlaneMotorCurve>(&in.burn))
    m.m_r = r.dry_mass_kg + motor->total_mass_kg - motor->propellant_mass_kg;
  else
    m.m_r = r.dry_mass_kg + std::get<PlaneConstantFlow>(in.burn).empty_mass_kg;
  m.m_o = m.m_r + propellant;
  m.x_cp_m = -r.static_margin_cal * r.diameter_m;
  for (double z : in.wind.altitude_m)
    if (z > 0.0)  // a row at or below the site is no kink of a flight above it
      m.wind_rows.push_back(z);
  return m;
}

// ---- The right-hand sides (sections 3, 4 and 5) ----------------------------------------------

struct Thrust {
  double thrust_N, mass_flow_kg_s;
};

Thrust thrust_at(const Model& m, std::size_t seg, double t) {
  if (seg >= m.burn.segments())
    return {0.0, 0.0};
  const double thrust = m.burn.thrust_in(seg, t);
  return {thrust, thrust / m.burn.c};
}

enum class Phase { kRail, kFree, kFall };

// On the rail: the motion along e = (cos E, sin E) only, m du/dt = T - q S Cd - m g sin E with
// q from w = u e - (W, 0) (section 5).
State rail_rate(const Model& m, const Thrust& f, const State& y) {
  const double u = y[kVx] * m.cos_e + y[kVz] * m.sin_e;
  const double wx = u * m.cos_e - m.in.wind.at(y[kZ]), wz = u * m.sin_e;
  const double rho = m.in.atmosphere->at(y[kZ]).density_kg_m3;
  const double drag = 0.5 * rho * (wx * wx + wz * wz) * m.area_m2 * m.in.rocket.drag_coefficient;
  const double a = (f.thrust_N - drag) / y[kMass] - m.in.gravity->at(y[kZ]) * m.sin_e;
  return {u * m.cos_e, u * m.sin_e, a * m.cos_e, a * m.sin_e, 0.0, 0.0, -f.mass_flow_kg_s};
}

// The point mass in calm air: m dV/dt = (T - q S Cd) e - m g (0, 1), e = V / |V| (section 4).
State point_rate(const Model& m, const Thrust& f, const State& y) {
  const double speed = std::hypot(y[kVx], y[kVz]);
  const double ex = speed > 0.0 ? y[kVx] / speed : m.cos_e;
  const double ez = speed > 0.0 ? y[kVz] / speed : m.sin_e;
  const double rho = m.in.atmosphere->at(y[kZ]).density_kg_m3;
  const double drag = 0.5 * rho * speed * speed * m.area_m2 * m.in.rocket.drag_coefficient;
  const double a = (f.thrust_N - drag) / y[kMass];
  return {y[kVx], y[kVz], a * ex, a * ez - m.in.gravity->at(y[kZ]), 0.0, 0.0, -f.mass_flow_kg_s};
}

// The air-relative velocity w = V - (W(z), 0) in the body's axes.
struct BodyAir {
  double w_e, w_n, speed, alpha;  // w . e, w . n, |w|, atan2(w . n, w . e)
};

BodyAir body_air(const Model& m, const State& y) {
  const double wx = y[kVx] - m.in.wind.at(y[kZ]), wz = y[kVz];
  const double ex = std::cos(y[kTheta]), ez = std::sin(y[kTheta]);
  const double w_e = wx * ex + wz * ez, w_n = -wx * ez + wz * ex;
  return {w_e, w_n, std::hypot(wx, wz), std::atan2(w_n, w_e)};
}

// The rigid body (section 3, its equations):
//   m dV/dt = T e - q S Cd e + (N - rho |w| S CN_alpha x_cp omega / 2) n - m g (0, 1)
//   I domega/dt = x_cp N - rho |w| S K_d omega / 2 - (dI/dt) omega, I = I_dry + m_p k^2
State body_rate(const Model& m, const Thrust& f, const State& y) {
  const PlaneRocket& r = m.in.rocket;
  const BodyAir air = body_air(m, y);
  const double rho = m.in.atmosphere->at(y[kZ]).density_kg_m3;
  const double qs = 0.5 * rho * air.speed * air.speed * m.area_m2;
  const double half_rho_w_s = 0.5 * rho * air.speed * m.area_m2;
  const double normal = -qs * r.normal_force_slope_per_rad * air.alpha;
  const double normal_total =
      normal - half_rho_w_s * r.normal_force_slope_per_rad * m.x_cp_m * y[kOmega];
  const double axial = f.thrust_N - qs * r.drag_coefficient;
  const double ex = std::cos(y[kTheta]), ez = std::sin(y[kTheta]);
  const double inertia = r.pitch_inertia_kg_m2 + (y[kMass] - m.m_r) * m.burn.k2;
  const double inertia_rate = -m.burn.k2 * f.mass_flow_kg_s;
  const double moment = m.x_cp_m * normal - half_rho_w_s * r.pitch_damping_m2 * y[kOmega];
  return {y[kVx],
          y[kVz],
          (axial * ex - normal_total * ez) / y[kMass],
          (axial * ez + normal_total * ex) / y[kMass] - m.in.gravity->at(y[kZ]),
          y[kOmega],
          (moment - inertia_rate * y[kOmega]) / inertia,
          -f.mass_flow_kg_s};
}

// The ballistic fall after the apogee (section 5): the drag against the air-relative velocity,
// the attitude not followed.
State fall_rate(const Model& m, const State& y) {
  const double wx = y[kVx] - m.in.wind.at(y[kZ]), wz = y[kVz];
  const double speed = std::hypot(wx, wz);
  const double rho = m.in.atmosphere->at(y[kZ]).density_kg_m3;
  const double k = 0.5 * rho * speed * m.area_m2 * m.in.rocket.drag_coefficient / y[kMass];
  return {y[kVx], y[kVz], -k * wx, -k * wz - m.in.gravity->at(y[kZ]), 0.0, 0.0, 0.0};
}

State rate(const Model& m, Phase p, std::size_t seg, double t, const State& y) {
  if (p == Phase::kFall)
    return fall_rate(m, y);
  const Thrust f = thrust_at(m, seg, t);
  if (p == Phase::kRail)
    return rail_rate(m, f, y);
  return m.in.rocket.point_mass ? point_rate(m, f, y) : body_rate(m, f, y);
}

// d alpha / dt = (w_e (a_w . n) - w_n (a_w . e)) / |w|^2 - omega, a_w = dV/dt - (W'(z) V_z, 0):
// its roots are the extrema of the angle of attack.
double alpha_rate(const Model& m, std::size_t seg, double t, const State& y) {
  const State dy = rate(m, Phase::kFree, seg, t, y);
  const BodyAir air = body_air(m, y);
  const double ax = dy[kVx] - m.in.wind.slope(y[kZ]) * y[kVz], az = dy[kVz];
  const double ex = std::cos(y[kTheta]), ez = std::sin(y[kTheta]);
  const double a_e = ax * ex + az * ez, a_n = -ax * ez + az * ex;
  return (air.w_e * a_n - air.w_n * a_e) / (air.speed * air.speed) - y[kOmega];
}

// ---- The integrator: classical RK4, events on the partial step ---------------------------------

State axpy(const State& y, double h, const State& k) {
  State out;
  for (std::size_t i = 0; i < y.size(); ++i)
    out[i] = y[i] + h * k[i];
  return out;
}

// One classical RK4 step of length h from (t, y) on the thrust interval `seg`.
State rk4(const Model& m, Phase p, std::size_t seg, double t, const State& y, double h) {
  const State k1 = rate(m, p, seg, t, y);
  const State k2 = rate(m, p, seg, t + 0.5 * h, axpy(y, 0.5 * h, k1));
  const State k3 = rate(m, p, seg, t + 0.5 * h, axpy(y, 0.5 * h, k2));
  const State k4 = rate(m, p, seg, t + h, axpy(y, h, k3));
  State out;
  for (std::size_t i = 0; i < y.size(); ++i)
    out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return out;
}

// The flight as it goes: phase, time, state, the thrust interval and the wind-table layer (the
// number of wind_rows at or below z).
struct Flow {
  Phase phase;
  double t;
  State y;
  std::size_t seg;
  std::size_t layer = 0;
};

// The shortest h' in (0, h] at which `crossed(h')` holds, crossed(h) being true, by bisection to
// the last bit; each trial a single RK4 step of length h' from the step's start.
template <class Crossed>
double first_crossing(Crossed crossed, double h) {
  double lo = 0.0, hi = h;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi)
      break;
    (crossed(mid) ? hi : lo) = mid;
  }
  return hi;
}

enum class Event { kNone, kRailExit, kApogee, kImpact, kRowUp, kRowDown };

double event_value(const Model& m, const Flow& f, Event e, const State& y) {
  switch (e) {
    case Event::kRailExit:
      return y[kX] * m.cos_e + y[kZ] * m.sin_e - m.in.launch.rail_length_m;
    case Event::kApogee:
      return y[kVz];
    case Event::kImpact:
      return y[kZ];
    case Event::kRowUp:
      return y[kZ] - m.wind_rows[f.layer];
    case Event::kRowDown:
      return y[kZ] - m.wind_rows[f.layer - 1];
    case Event::kNone:
      break;
  }
  return 0.0;
}

// Rising events cross from below 0 to >= 0, falling ones from above 0 to <= 0.
bool crossed(Event e, double g0, double g1) {
  const bool rising = e == Event::kRailExit || e == Event::kRowUp;
  return rising ? (g0 < 0.0 && g1 >= 0.0) : (g0 > 0.0 && g1 <= 0.0);
}

// What a run records beside its end.
struct Recorder {
  double* max_alpha_rad = nullptr;  // the largest |alpha| (rigid body, free flight) when set
  bool burnout_seen = false;
  double burnout_time_s = 0, burnout_path_angle_rad = 0;
  long steps = 0;
  int alpha_wraps = 0;
};

// |alpha| at the end of the step [t, t + h] from y to y1, and at the step's extrema of alpha.
void record_alpha(const Model& m, const Flow& f, double h, const State& y1, Recorder& rec) {
  double& best = *rec.max_alpha_rad;
  const double alpha1 = body_air(m, y1).alpha;
  best = std::max(best, std::abs(alpha1));
  if (std::abs(alpha1 - body_air(m, f.y).alpha) > std::numbers::pi)
    ++rec.alpha_wraps;  // through +-180 degrees: the normal force -q S CN_alpha alpha jumps
  const double r0 = alpha_rate(m, f.seg, f.t, f.y);
  if ((r0 > 0.0) == (alpha_rate(m, f.seg, f.t + h, y1) > 0.0))
    return;
  const double hs = first_crossing(
      [&](double hp) {
        const State yp = rk4(m, f.phase, f.seg, f.t, f.y, hp);
        return (alpha_rate(m, f.seg, f.t + hp, yp) > 0.0) != (r0 > 0.0);
      },
      h);
  best = std::max(best, std::abs(body_air(m, rk4(m, f.phase, f.seg, f.t, f.y, hs)).alpha));
}

// The events a step of flow f watches: the terminal one and the wind-table rows around it.
std::vector<Event> watched(const Model& m, const Flow& f, Event terminal) {
  std::vector<Event> out{terminal};
  if (f.layer < m.wind_rows.size())
    out.push_back(Event::kRowUp);
  if (f.layer > 0)
    out.push_back(Event::kRowDown);
  return out;
}

// The nominal step shortened so that the steps land on the end of the thrust interval.
double step_length(const Model& m, const Flow& f, double step_s, bool* lands_on_row) {
  *lands_on_row = false;
  if (f.seg >= m.burn.segments())
    return step_s;
  const double left = m.burn.t[f.seg + 1] - f.t;
  const double n = std::ceil(left / step_s * (1.0 - 1e-12));
  *lands_on_row = n <= 1.0;
  return *lands_on_row ? left : left / n;
}

// The earliest event in the step of length h from f: its kind, and h cut to it.
Event first_event(const Model& m, const Flow& f, Event terminal, const State& y1, double* h) {
  Event first = Event::kNone;
  double h_first = *h;
  for (Event e : watched(m, f, terminal)) {
    const double g0 = event_value(m, f, e, f.y);
    if (!crossed(e, g0, event_value(m, f, e, y1)))
      continue;
    const double hs = first_crossing(
        [&](double hp) {
          return crossed(e, g0, event_value(m, f, e, rk4(m, f.phase, f.seg, f.t, f.y, hp)));
        },
        *h);
    if (first == Event::kNone || hs < h_first) {
      first = e;
      h_first = hs;
    }
  }
  *h = h_first;
  return first;
}

// Moves f to the end of a step of length h, landing on the row exactly when lands_on_row.
void advance(const Model& m, Flow& f, double h, bool lands_on_row, const State& y1, Recorder& rec) {
  f.y = y1;
  if (!lands_on_row) {
    f.t += h;
    return;
  }
  f.t = m.burn.t[++f.seg];
  if (f.seg == m.burn.segments()) {  // burnout: the closed form of the mass
    f.y[kMass] = m.m_r;
    rec.burnout_seen = true;
    rec.burnout_time_s = f.t;
    rec.burnout_path_angle_rad = std::atan2(f.y[kVz], f.y[kVx]);
  }
}

// Integrates f until the event `terminal`, stepping through the wind-table rows.
void run(const Model& m, Flow& f, Event terminal, double step_s, Recorder& rec) {
  for (;;) {
    bool lands_on_row = false;
    double h = step_length(m, f, step_s, &lands_on_row);
    State y1 = rk4(m, f.phase, f.seg, f.t, f.y, h);
    const double h_full = h;
    const Event e = first_event(m, f, terminal, y1, &h);
    if (e != Event::kNone) {
      y1 = rk4(m, f.phase, f.seg, f.t, f.y, h);
      lands_on_row = lands_on_row && h == h_full;
    }
    if (rec.max_alpha_rad)
      record_alpha(m, f, h, y1, rec);
    advance(m, f, h, lands_on_row, y1, rec);
    ++rec.steps;
    if (f.phase == Phase::kRail && f.y[kVx] * m.cos_e + f.y[kVz] * m.sin_e < 0.0)
      throw std::runtime_error("plane reference: the rocket slides back down the rail");
    if (e == Event::kRowUp)
      ++f.layer;
    else if (e == Event::kRowDown)
      --f.layer;
    else if (e == terminal)
      return;
  }
}

// ---- Lift-off (section 5): the first t with T - q S Cd - m g sin E > 0 at rest ---------------

// The net force along the rail at rest at time t on interval seg (N).
double net_force_at_rest(const Model& m, std::size_t seg, double t) {
  const double w = m.in.wind.at(0.0);
  const double drag = 0.5 * m.in.atmosphere->at(0.0).density_kg_m3 * w * w * m.area_m2 *
                      m.in.rocket.drag_coefficient;
  const double mass = m.m_o - m.burn.burnt_kg(seg, t);
  return m.burn.thrust_in(seg, t) - drag - mass * m.in.gravity->at(0.0) * m.sin_e;
}

// A point of interval seg where the net force at rest is positive, if any, with no root
// between it and a non-positive start: F = A + B tau + C tau^2 on the interval, with
// B = T' + g sin E T_i / c and C = g sin E T' / (2 c), is largest at an end or, C < 0, at its
// vertex, and between the start and that point it has one root.
std::optional<double> positive_point(const Model& m, std::size_t seg) {
  const double a = m.burn.t[seg], b = m.burn.t[seg + 1];
  const double gs = m.in.gravity->at(0.0) * m.sin_e;
  const double slope = (m.burn.thrust[seg + 1] - m.burn.thrust[seg]) / (b - a);
  const double bb = slope + gs * m.burn.thrust[seg] / m.burn.c;
  const double cc = gs * slope / (2.0 * m.burn.c);
  if (cc < 0.0) {
    const double vertex = -bb / (2.0 * cc);
    if (vertex > 0.0 && vertex < b - a && net_force_at_rest(m, seg, a + vertex) > 0.0)
      return a + vertex;
  }
  if (net_force_at_rest(m, seg, b) > 0.0)
    return b;
  return std::nullopt;
}

// At rest on the rail at lift-off, the first t where the net force at rest is positive.
Flow liftoff(const Model& m) {
  for (std::size_t seg = 0; seg < m.burn.segments(); ++seg) {
    const double a = m.burn.t[seg];
    auto positive = [&](double tau) { return net_force_at_rest(m, seg, a + tau) > 0.0; };
    double t = a;
    if (!positive(0.0)) {
      const std::optional<double> p = positive_point(m, seg);
      if (!p)
        continue;
      t = a + first_crossing(positive, *p - a);
    }
    const double theta = m.in.launch.elevation_deg * kRadPerDeg;
    Flow f{Phase::kRail, t, {0.0, 0.0, 0.0, 0.0, theta, 0.0, m.m_o - m.burn.burnt_kg(seg, t)}, seg};
    if (t >= m.burn.t[seg + 1])
      ++f.seg;
    return f;
  }
  throw std::runtime_error("plane reference: the thrust never lifts the rocket off");
}

double wind_anywhere(const PlaneWind& w) {
  double most = std::abs(w.speed_m_s);
  if (!w.altitude_m.empty()) {
    most = 0.0;
    for (double v : w.table_speed_m_s)
      most = std::max(most, std::abs(v));
  }
  return most;
}

double eng_header_length_m(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == ';')
      continue;
    std::istringstream fields(line);
    std::string name;
    double diameter_mm = 0, length_mm = 0;
    fields >> name >> diameter_mm >> length_mm;
    return length_mm / 1000.0;
  }
  throw std::runtime_error("plane reference: no RASP header");
}

}  // namespace

double PlaneWind::at(double z_m) const {
  if (altitude_m.empty())
    return speed_m_s;
  if (z_m <= altitude_m.front())
    return table_speed_m_s.front();
  if (z_m >= altitude_m.back())
    return table_speed_m_s.back();
  const std::size_t i =
      std::upper_bound(altitude_m.begin(), altitude_m.end(), z_m) - altitude_m.begin();
  const double u = (z_m - altitude_m[i - 1]) / (altitude_m[i] - altitude_m[i - 1]);
  return table_speed_m_s[i - 1] + u * (table_speed_m_s[i] - table_speed_m_s[i - 1]);
}

double PlaneWind::slope(double z_m) const {
  if (altitude_m.empty() || z_m <= altitude_m.front() || z_m >= altitude_m.back())
    return 0.0;
  const std::size_t i =
      std::upper_bound(altitude_m.begin(), altitude_m.end(), z_m) - altitude_m.begin();
  return (table_speed_m_s[i] - table_speed_m_s[i - 1]) / (altitude_m[i] - altitude_m[i - 1]);
}

PlaneReferenceResult fly_plane_reference(const PlaneReferenceInput& in,
                                         const PlaneReferenceSettings& s) {
  if (in.rocket.point_mass && wind_anywhere(in.wind) > 0.0)
    throw std::invalid_argument("plane reference: a point mass flies in calm air only");
  // From rest off no rail a point mass turns at once across the rail: T = m g sin E at
  // lift-off, so dV/dt = g cos E (sin E, -cos E) and e = V / |V| follows it.
  if (in.rocket.point_mass && in.launch.rail_length_m == 0.0 && in.launch.elevation_deg < 90.0)
    throw std::invalid_argument("plane reference: a point mass below 90 degrees needs a rail");
  if (!(s.step_s > 0.0))
    throw std::invalid_argument("plane reference: the step must be > 0");
  const Model m = model_of(in);
  Flow f = liftoff(m);
  PlaneReferenceResult r;
  Recorder rec;
  r.liftoff_time_s = f.t;
  if (in.launch.rail_length_m > 0.0)
    run(m, f, Event::kRailExit, s.step_s, rec);
  r.rail_exit_time_s = f.t;
  r.rail_exit_velocity_m_s = std::hypot(f.y[kVx], f.y[kVz]);
  f.phase = Phase::kFree;
  double max_alpha = 0.0, max_descent_alpha = 0.0;
  if (!in.rocket.point_mass) {
    rec.max_alpha_rad = &max_alpha;
    max_alpha = std::abs(body_air(m, f.y).alpha);
  }
  run(m, f, Event::kApogee, s.step_s, rec);
  r.apogee_m = f.y[kZ];
  r.downrange_at_apogee_m = f.y[kX];
  r.apogee_time_s = f.t;
  r.max_angle_of_attack_deg = max_alpha / kRadPerDeg;
  if (s.to_impact) {
    rec.max_alpha_rad = nullptr;  // the fall does not follow the attitude
    f.phase = Phase::kFall;
    run(m, f, Event::kImpact, s.step_s, rec);
    r.impact_range_m = f.y[kX];
    r.impact_time_s = f.t;
    r.max_descent_angle_of_attack_deg = max_descent_alpha / kRadPerDeg;
  }
  r.burnout_time_s = rec.burnout_time_s;
  r.flight_path_angle_at_burnout_deg = rec.burnout_path_angle_rad / kRadPerDeg;
  r.steps = rec.steps;
  r.tail_first_crossings = rec.alpha_wraps;
  return r;
}

PlaneMotorCurve m1670_motor() {
  const std::string path = std::string(APOGEE_SOURCE_DIR) + "/configs/motors/Cesaroni_M1670.eng";
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  const MotorFile eng = parse_motor_file(text.str(), "eng", path);
  PlaneMotorCurve motor;
  motor.time_s = eng.curve.times();
  motor.thrust_N = eng.curve.thrusts();
  motor.propellant_mass_kg = eng.propellant_mass_kg.value();
  motor.total_mass_kg = eng.total_mass_kg.value();
  motor.diameter_m = eng.diameter_m.value();
  motor.length_m = eng_header_length_m(text.str());
  return motor;
}

PlaneReferenceInput plane_reference_input(const PlaneReferenceCase& c) {
  PlaneReferenceInput in;
  in.rocket = {8.0,
               0.098,
               0.5,
               c.point_mass,
               kCaseNormalForceSlope_per_rad,
               kCaseStaticMargin_cal,
               kCasePitchDamping_m2,
               kCasePitchInertia_kg_m2};
  if (c.constant_flow)
    in.burn = PlaneConstantFlow{1.0, 2000.0, 3.101, 2.130, 0.075, 0.757};
  else
    in.burn = m1670_motor();
  in.launch = {c.elevation_deg, c.rail_length_m};
  if (c.wind_table) {
    in.wind.altitude_m.assign(kCaseWindAltitude_m.begin(), kCaseWindAltitude_m.end());
    in.wind.table_speed_m_s.assign(kCaseWindSpeed_m_s.begin(), kCaseWindSpeed_m_s.end());
  } else {
    in.wind.speed_m_s = c.wind_m_s;
  }
  in.atmosphere = std::make_shared<UsStandardAtmosphere1976>(1400.0);
  in.gravity = std::make_shared<InverseSquareGravity>(us1976::kG0, 6371000.0, 1400.0);
  return in;
}

}  // namespace apogee::testing_support

// Flight loads and limits (flight_limits.hpp): the peaks of a flight's loads, the spec's limits,
// the limits a flight breaks or reaches, and the optimum of a family within them.

#include "apogee/case/flight_limits.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/case/case_solver.hpp"
#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/core/units.hpp"

namespace apogee {
namespace {

// A sample of a load: time and value.
struct LoadSample {
  double t, y;
};

// The peak at the sample (t1, y1), refined by the parabola through it and its neighbours
// (t0, y0) and (t2, y2) (all in one smooth piece) when the vertex falls between them.
Peak parabola_peak(double t0, double y0, double t1, double y1, double t2, double y2) {
  const Peak p{y1, t1};
  // Equal times mark a step of the thrust (the direct method samples both sides): no parabola.
  if (!(t0 < t1 && t1 < t2) || !std::isfinite(y0) || !std::isfinite(y2))
    return p;
  // Divided differences: y = y1 + d1 (t - t1) + d2 (t - t1)(t - t0)...
  const double d01 = (y1 - y0) / (t1 - t0), d12 = (y2 - y1) / (t2 - t1);
  const double c2 = (d12 - d01) / (t2 - t0);
  if (!(c2 < 0.0))
    return p;
  const double c1 = d01 - c2 * (t1 + t0);  // y = c2 t^2 + c1 t + c0
  const double t_star = -c1 / (2.0 * c2);
  if (!(t_star > t0 && t_star < t2))
    return p;
  const double c0 = y1 - c2 * t1 * t1 - c1 * t1;
  const double y_star = c2 * t_star * t_star + c1 * t_star + c0;
  // A parabola on very unequal spacings can overshoot wildly: refine by at most the three
  // samples' own spread.
  if (y_star > y1 && y_star - y1 <= y1 - std::min(y0, y2))
    return {y_star, t_star};
  return p;
}

// The peak at the sample s[1] between its neighbours s[0] and s[2], refined by the cubic
// through them and a fourth sample s[3] beyond s[0] or s[2] (all in one smooth piece): the
// cubic's largest value on (t0, t2) where it is concave, by at most the samples' spread.
Peak cubic_peak(const LoadSample (&s)[4]) {
  const Peak p{s[1].y, s[1].t};
  for (const LoadSample& x : s) {
    if (!std::isfinite(x.y))
      return p;
  }
  // Newton's divided differences on tau = t - t1, expanded into y = c0 + c1 tau + ... c3 tau^3.
  double tau[4], d[4], c[4] = {0, 0, 0, 0}, basis[4] = {1, 0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    tau[i] = s[i].t - s[1].t;
    d[i] = s[i].y;
  }
  for (int j = 1; j < 4; ++j) {
    for (int i = 3; i >= j; --i)
      d[i] = (d[i] - d[i - 1]) / (tau[i] - tau[i - j]);
  }
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i)
      c[i] += d[j] * basis[i];
    for (int i = 3; i > 0; --i)  // basis *= (tau - tau_j)
      basis[i] = basis[i - 1] - tau[j] * basis[i];
    basis[0] *= -tau[j];
  }
  auto value = [&](double x) { return c[0] + x * (c[1] + x * (c[2] + x * c[3])); };
  // The stationary points: c1 + 2 c2 tau + 3 c3 tau^2 = 0 (the stable quadratic formula).
  const double A = 3.0 * c[3], B = 2.0 * c[2], C = c[1];
  double roots[2] = {NAN, NAN};
  if (A == 0.0) {
    roots[0] = -C / B;
  } else if (const double disc = B * B - 4.0 * A * C; disc >= 0.0) {
    const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
    roots[0] = q / A;
    roots[1] = C / q;
  }
  Peak best = p;
  const double lo = std::min(tau[0], tau[2]), hi = std::max(tau[0], tau[2]);
  for (double r : roots) {
    if (r > lo && r < hi && B + 2.0 * A * r < 0.0 && value(r) > best.value)
      best = {value(r), s[1].t + r};
  }
  if (best.value - s[1].y <= s[1].y - std::min(s[0].y, s[2].y))
    return best;
  return p;
}

// The largest sample s[2] of a load, with its neighbours s[1], s[3] and theirs s[0], s[4] where
// `usable` (in the same smooth piece as s[2] and the samples between, at increasing times).
// Refined by the lower of the two cubics through four of them (each within the step to the
// fourth power of the peak; the lower keeps the load from passing what the flight reaches);
// by the parabola through s[1], s[2], s[3] where only those three are usable; not at all
// where s[1] or s[3] is not.
Peak refined_peak(const LoadSample (&s)[5], const bool (&usable)[5]) {
  if (!usable[1] || !usable[3])
    return {s[2].y, s[2].t};
  if (!usable[0] && !usable[4])
    return parabola_peak(s[1].t, s[1].y, s[2].t, s[2].y, s[3].t, s[3].y);
  Peak best{INFINITY, s[2].t};
  if (usable[0]) {
    const Peak left = cubic_peak({s[1], s[2], s[3], s[0]});
    best = left;
  }
  if (usable[4]) {
    const Peak right = cubic_peak({s[1], s[2], s[3], s[4]});
    if (right.value < best.value)
      best = right;
  }
  return best;
}

// True when one of the ascending `kinks` lies strictly between the least and the largest of
// the values v[a..b] (NaN values locate no kink).
bool kink_between(const std::vector<double>& kinks, const std::vector<double>& v, std::size_t a,
                  std::size_t b) {
  const auto [lo, hi] = std::minmax_element(v.begin() + static_cast<std::ptrdiff_t>(a),
                                            v.begin() + static_cast<std::ptrdiff_t>(b) + 1);
  for (std::size_t i = a; i <= b; ++i) {
    if (!std::isfinite(v[i]))
      return false;
  }
  const auto next = std::upper_bound(kinks.begin(), kinks.end(), *lo);
  return next != kinks.end() && *next < *hi;
}

// True when the loads are smooth across the samples a < b of the series: one phase, times
// increasing, and none of its kinks (in time, Mach number or altitude) strictly between the
// first and the last. Samples at a kink end a smooth piece: a kink at an inner one cuts it.
bool one_smooth_piece(const TimeSeries& s, std::size_t a, std::size_t b) {
  for (std::size_t i = a + 1; i <= b; ++i) {
    if (s.phase[i] != s.phase[a] || !(s.t_s[i] > s.t_s[i - 1]))
      return false;
  }
  const LoadKinks& kinks = s.kinks;
  return !kink_between(kinks.time_s, s.t_s, a, b) && !kink_between(kinks.altitude_m, s.h_m, a, b) &&
         (s.mach.size() != s.size() || !kink_between(kinks.mach, s.mach, a, b));
}

// The largest sample of `y` (NaN samples skipped), refined (refined_peak) by the samples around
// it that lie in one smooth piece with it.
Peak peak_of(const TimeSeries& s, const std::vector<double>& y) {
  const std::size_t n = y.size();
  std::size_t k = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(y[i]) && (k == n || y[i] > y[k]))
      k = i;
  }
  if (k == n)
    return {};
  if (k == 0 || k + 1 >= n)
    return {y[k], s.t_s[k]};
  LoadSample around[5];
  bool usable[5] = {false, false, false, false, false};
  for (int j = 0; j < 5; ++j) {
    if (k + static_cast<std::size_t>(j) < 2 || k + static_cast<std::size_t>(j) - 2 >= n)
      continue;
    const std::size_t i = k + static_cast<std::size_t>(j) - 2;
    around[j] = {s.t_s[i], y[i]};
    usable[j] = j == 2 || one_smooth_piece(s, std::min(i, k - 1), std::max(i, k + 1));
  }
  usable[0] = usable[0] && usable[1] && usable[3];
  usable[4] = usable[4] && usable[1] && usable[3];
  return refined_peak(around, usable);
}

double shortest_burn_phase(const TimeSeries& s) {
  double shortest = std::nan("");
  std::size_t start = 0;
  for (std::size_t i = 1; i <= s.size(); ++i) {
    if (i == s.size() || s.phase[i] != s.phase[start]) {
      const std::string& name = s.phase[start];
      if (name != "coast" && name != "pad" && name != "impulse") {
        const double length = s.t_s[i - 1] - s.t_s[start];
        if (!(length >= shortest))
          shortest = length;
      }
      start = i;
    }
  }
  return shortest;
}

}  // namespace

Peak PeakTracker::peak() const {
  if (!found_)
    return {};
  const LoadSample around[5] = {{before_[0].t, before_[0].y},
                                {before_[1].t, before_[1].y},
                                {best_.t, best_.y},
                                {after_[0].t, after_[0].y},
                                {after_[1].t, after_[1].y}};
  // One phase: usable where present at increasing times.
  const bool inner =
      before_count_ >= 1 && after_count_ >= 1 && before_[1].t < best_.t && best_.t < after_[0].t;
  const bool usable[5] = {inner && before_count_ == 2 && before_[0].t < before_[1].t, inner, true,
                          inner, inner && after_count_ == 2 && after_[0].t < after_[1].t};
  return refined_peak(around, usable);
}

FlightLoads loads_of(const TimeSeries& s) {
  FlightLoads l;
  for (const auto& e : s.extras) {
    if (e.name == "impulse_propellant_kg")
      l.impulse = std::any_of(e.values.begin(), e.values.end(), [](double m) { return m > 0; });
  }
  if (!l.impulse) {
    l.thrust_N = peak_of(s, s.thrust_N);
    l.acceleration_m_s2 = peak_of(s, s.a_m_s2);
  }
  l.dynamic_pressure_Pa = peak_of(s, s.dynamic_pressure_Pa);
  l.mach = peak_of(s, s.mach);
  l.shortest_phase_s = shortest_burn_phase(s);
  return l;
}

LoadKinks load_kinks(const FlightModel& model) {
  LoadKinks k;
  k.mach = model.drag->kinks();
  k.altitude_m = model.atmosphere->kinks();
  return k;
}

FlightLimits flight_limits(const CaseSpec& spec) {
  FlightLimits l;
  l.thrust_N = spec.max_thrust_N();
  if (spec.max_acceleration_g) {
    const double a_max = *spec.max_acceleration_g * units::kStandardGravity;
    if (!(a_max * spec.models.rtol > spec.gravity_m_s2))  // else beyond the solvers' resolution
      l.acceleration_m_s2 = a_max;
  }
  l.dynamic_pressure_Pa = spec.max_dynamic_pressure_Pa;
  return l;
}

bool has_path_limits(const CaseSpec& spec) {
  const FlightLimits l = flight_limits(spec);
  return l.acceleration_m_s2 || l.dynamic_pressure_Pa;
}

namespace {

struct LimitOf {
  const char* key;
  std::optional<double> FlightLimits::*limit;
  Peak FlightLoads::*peak;
  bool impulse_breaks;
};
const LimitOf kLimits[] = {
    {"engine.max_thrust_to_weight", &FlightLimits::thrust_N, &FlightLoads::thrust_N, true},
    {"vehicle.max_acceleration_g", &FlightLimits::acceleration_m_s2,
     &FlightLoads::acceleration_m_s2, true},
    {"vehicle.max_dynamic_pressure_Pa", &FlightLimits::dynamic_pressure_Pa,
     &FlightLoads::dynamic_pressure_Pa, false},
};

// load / limit - 1 (> 0: broken); an impulse breaks a thrust or acceleration limit.
double excess(const LimitOf& k, const FlightLoads& loads, double limit) {
  if (loads.impulse && k.impulse_breaks)
    return 1.0;
  return (loads.*k.peak).value / limit - 1.0;
}

}  // namespace

std::vector<std::string> broken_limits(const FlightLoads& loads, const FlightLimits& limits) {
  std::vector<std::string> broken;
  for (const LimitOf& k : kLimits) {
    if (const auto& limit = limits.*k.limit; limit && excess(k, loads, *limit) > kLimitSlack)
      broken.emplace_back(k.key);
  }
  return broken;
}

std::vector<std::string> reached_limits(const FlightLoads& loads, const FlightLimits& limits) {
  std::vector<std::string> reached;
  for (const LimitOf& k : kLimits) {
    if (const auto& limit = limits.*k.limit; limit && excess(k, loads, *limit) >= -kLimitReached)
      reached.emplace_back(k.key);
  }
  return reached;
}

std::optional<std::string> impulse_like(const FlightLoads& l) {
  if (l.impulse)
    return "the program starts with an impulse (infinite thrust): a mathematical optimum, not a "
           "flyable burn; bound it with engine.max_thrust_to_weight";
  const double a_g = l.acceleration_m_s2.value / units::kStandardGravity;
  if (a_g > kImpulseLikeAcceleration_g)
    return fmt::format(
        "the peak acceleration is {:.4g} g (above {} g): an impulse-like burn; "
        "bound it with vehicle.max_acceleration_g or engine.max_thrust_to_weight",
        a_g, kImpulseLikeAcceleration_g);
  if (l.shortest_phase_s < kImpulseLikePhase_s)
    return fmt::format("a burn phase lasts {:.3g} s (under {} s): an impulse-like burn",
                       l.shortest_phase_s, kImpulseLikePhase_s);
  return std::nullopt;
}

LimitedOptimum limited_optimum(const std::function<FamilyFlight(double)>& fly, double x_opt,
                               double feasible_end, bool loads_grow, const FlightLimits& limits,
                               const char* family) {
  LimitedOptimum r;
  r.unconstrained_decision = r.decision = x_opt;
  r.unconstrained = r.flight = fly(x_opt);
  // The largest excess over the limits, load / limit - 1, and the limit it is of.
  auto worst = [&](const FlightLoads& loads, const char** key) {
    double e = -1.0;
    for (const LimitOf& k : kLimits) {
      const auto& limit = limits.*k.limit;
      if (limit && excess(k, loads, *limit) > e) {
        e = excess(k, loads, *limit);
        if (key)
          *key = k.key;
      }
    }
    return e;
  };
  if (worst(r.unconstrained.loads, nullptr) <= kLimitSlack)
    return r;
  // March from x_opt towards the mild end until every limit holds (the loads need not be
  // monotonic far from the optimum: in dense air the slowest flows reach a high terminal speed),
  // by steps of 5 %, then 25 % after 20 steps; then the root of the worst excess in that step.
  double x = x_opt;
  double e = worst(r.unconstrained.loads, nullptr);
  const char* key = "";
  for (int step = 0; e > 0.0; ++step) {
    const double factor = step < 20 ? 1.05 : 1.25;
    const double next =
        loads_grow ? std::max(x / factor, feasible_end) : std::min(x * factor, feasible_end);
    const char* next_key = "";
    const double e_next = worst(fly(next).loads, &next_key);
    if (e_next <= 0.0) {
      auto f = [&](double y) { return worst(fly(y).loads, nullptr); };
      const RootBracket root = loads_grow ? solve_bracketed(f, next, x, e_next, e)
                                          : solve_bracketed(f, x, next, e, e_next);
      r.decision = loads_grow ? root.lower : root.upper;             // the side within the limits
      worst(fly(loads_grow ? root.upper : root.lower).loads, &key);  // the one that binds
      r.active = key;
      r.flight = fly(r.decision);
      return r;
    }
    if (next == feasible_end) {
      r.infeasible = fmt::format(
          "no {} burn keeps within {} (the mildest in the search bounds, {:.6g}, gives {} times "
          "the limit)",
          family, next_key, feasible_end, value_text(1.0 + e_next));
      r.active = next_key;
      return r;
    }
    x = next;
    e = e_next;
  }
  return r;
}

}  // namespace apogee

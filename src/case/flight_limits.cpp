#include "apogee/case/flight_limits.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/case/case_solver.hpp"
#include "apogee/core/error.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/core/units.hpp"

namespace apogee {
namespace {

// The peak at the sample (t1, y1), refined by the parabola through it and its neighbours
// (t0, y0) and (t2, y2) (all in one phase) when the vertex falls between them.
Peak refined_peak(double t0, double y0, double t1, double y1, double t2, double y2) {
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

// The largest sample of `y` (NaN samples skipped), refined by the parabola through it and its
// neighbours when all three lie in one phase and the vertex falls between them.
Peak peak_of(const std::vector<double>& t, const std::vector<double>& y,
             const std::vector<std::string>& phase) {
  std::size_t k = y.size();
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (std::isfinite(y[i]) && (k == y.size() || y[i] > y[k]))
      k = i;
  }
  if (k == y.size())
    return {};
  if (k == 0 || k + 1 >= y.size() || phase[k - 1] != phase[k] || phase[k + 1] != phase[k])
    return {y[k], t[k]};
  return refined_peak(t[k - 1], y[k - 1], t[k], y[k], t[k + 1], y[k + 1]);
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
  if (!has_before_ || !has_after_)
    return {best_.y, best_.t};
  return refined_peak(before_.t, before_.y, best_.t, best_.y, after_.t, after_.y);
}

FlightLoads loads_of(const TimeSeries& s) {
  FlightLoads l;
  for (const auto& e : s.extras) {
    if (e.name == "impulse_propellant_kg")
      l.impulse = std::any_of(e.values.begin(), e.values.end(), [](double m) { return m > 0; });
  }
  if (!l.impulse) {
    l.thrust_N = peak_of(s.t_s, s.thrust_N, s.phase);
    l.acceleration_m_s2 = peak_of(s.t_s, s.a_m_s2, s.phase);
  }
  l.dynamic_pressure_Pa = peak_of(s.t_s, s.dynamic_pressure_Pa, s.phase);
  l.mach = peak_of(s.t_s, s.mach, s.phase);
  l.shortest_phase_s = shortest_burn_phase(s);
  return l;
}

FlightLimits flight_limits(const CaseSpec& spec) {
  FlightLimits l;
  l.thrust_N = spec.max_thrust_N();
  if (spec.max_acceleration_g)
    l.acceleration_m_s2 = *spec.max_acceleration_g * units::kStandardGravity;
  l.dynamic_pressure_Pa = spec.max_dynamic_pressure_Pa;
  return l;
}

bool has_path_limits(const CaseSpec& spec) {
  return spec.max_acceleration_g || spec.max_dynamic_pressure_Pa;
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
          "no {} burn keeps within {} (the mildest in the search bounds, {:.6g}, gives {:.6g} "
          "times the limit)",
          family, next_key, feasible_end, 1.0 + e_next);
      r.active = next_key;
      return r;
    }
    x = next;
    e = e_next;
  }
  return r;
}

}  // namespace apogee

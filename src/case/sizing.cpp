#include "apogee/case/sizing.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/roots.hpp"

namespace apogee {

namespace {

struct Probe {
  double x, f;  // the leaf's value, the optimal apogee minus the target there
};

// The bracket's second probe: 2x, or x/2 where 2x is beyond the bounds, or the farther bound.
double second_probe(double x, double lo, double hi) {
  if (2.0 * x <= hi)
    return 2.0 * x;
  if (0.5 * x >= lo)
    return 0.5 * x;
  return hi - x > x - lo ? hi : lo;
}

PhysicsError out_of_reach(double target, Strategy strategy, const std::string& path, double lo,
                          double hi, const Probe& a, const Probe& b) {
  return PhysicsError(fmt::format(
      "the target apogee {} m is out of reach for {} with {} in [{}, {}]: the optimal apogee is "
      "{:.6g} m at {:.6g} and {:.6g} m at {:.6g} (widen --bounds)",
      target, strategy_id(strategy), path, lo, hi, a.f + target, a.x, b.f + target, b.x));
}

}  // namespace

double optimal_apogee(const CaseSpec& c, Strategy strategy) {
  if (strategy == Strategy::kThrustCurve)
    throw UsageError("sizing applies to constant-q, constant-mdot and optimal");
  const StrategySelection only = StrategySelection::of({strategy});
  const CaseResult r = solve_case(c, {}, only);
  if (strategy == Strategy::kOptimal)
    return r.optimal->trajectory.apogee_m;
  const StrategyOptimum& s = strategy == Strategy::kConstantQ ? *r.constant_q : *r.constant_mdot;
  if (s.limited && !s.limited->infeasible.empty())
    throw PhysicsError(s.limited->infeasible);
  return s.trajectory.apogee_m;
}

SizingResult size_for_apogee(const std::function<CaseSpec(double)>& case_at, Strategy strategy,
                             const std::string& path, double nominal, double target, double lo,
                             double hi) {
  if (!(lo > 0.0 && lo < hi && std::isfinite(hi) && target > 0.0 && std::isfinite(target))) {
    throw UsageError(fmt::format("sizing needs 0 < LO < HI and a target > 0, got [{}, {}], {} m",
                                 lo, hi, target));
  }
  SizingResult r;
  r.strategy = strategy;
  // A value the model cannot fly (no lift-off, no feasible burn) reaches nothing: 0 m.
  auto excess = [&](double x) {
    ++r.evaluations;
    try {
      return optimal_apogee(case_at(x), strategy) - target;
    } catch (const PhysicsError&) {
      return -target;
    }
  };
  // Two distinct probes: the nominal value and its double (its half, or the far bound, where
  // the double leaves the bounds). Their order gives the apogee's direction.
  Probe a{std::clamp(nominal, lo, hi), 0.0};
  a.f = excess(a.x);
  Probe b{second_probe(a.x, lo, hi), 0.0};
  b.f = excess(b.x);
  r.apogee_grows = (b.f >= a.f) == (b.x > a.x);
  if ((a.f < 0.0) == (b.f < 0.0) && b.f != 0.0) {
    // Walk from the probe further towards the target by factors of 2 until the sign changes.
    const bool up = (a.f < 0.0) == r.apogee_grows;
    if ((b.x > a.x) != up)
      std::swap(a, b);
    while ((a.f < 0.0) == (b.f < 0.0) && b.f != 0.0) {
      const double next = up ? std::min(hi, 2.0 * b.x) : std::max(lo, 0.5 * b.x);
      if (next == b.x) {
        if (b.f < 0.0)
          throw out_of_reach(target, strategy, path, lo, hi, a, b);
        // The target is exceeded up to the bound: the bound is the answer.
        r.value = b.x;
        r.apogee_m = b.f + target;
        r.on_bound = true;
        return r;
      }
      a = b;
      b = Probe{next, excess(next)};
    }
  }
  if (b.x < a.x)
    std::swap(a, b);
  r.value = solve_bracketed(excess, a.x, b.x, a.f, b.f).root();
  r.apogee_m = excess(r.value) + target;
  return r;
}

}  // namespace apogee

#include "apogee/case/sizing.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/roots.hpp"

namespace apogee {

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
  // The bracket: from the nominal value outwards by factors of 2 until the sign changes, on
  // the side where the apogee moves towards the target.
  double a = std::clamp(nominal, lo, hi);
  double f_a = excess(a);
  double b = std::min(hi, 2.0 * a), f_b = excess(b);
  r.apogee_grows = f_b >= f_a;
  const bool up = (f_a < 0.0) == r.apogee_grows;  // which way the target lies
  if (!up) {
    b = std::max(lo, 0.5 * a);
    f_b = excess(b);
  }
  while ((f_a < 0.0) == (f_b < 0.0) && f_b != 0.0) {
    const double next = up ? std::min(hi, 2.0 * b) : std::max(lo, 0.5 * b);
    if (next == b) {
      throw PhysicsError(fmt::format(
          "the target apogee {} m is out of reach for {} with {} in [{}, {}]: the optimal "
          "apogee is {:.6g} m at {:.6g} and {:.6g} m at {:.6g} (widen --bounds)",
          target, strategy_id(strategy), path, lo, hi, f_a + target, a, f_b + target, b));
    }
    a = b;
    f_a = f_b;
    b = next;
    f_b = excess(b);
  }
  r.value =
      solve_bracketed(excess, std::min(a, b), std::max(a, b), a < b ? f_a : f_b, a < b ? f_b : f_a)
          .root();
  r.apogee_m = excess(r.value) + target;
  return r;
}

}  // namespace apogee

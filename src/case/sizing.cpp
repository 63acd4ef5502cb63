// Sizing: the value of one spec leaf at which a strategy's apogee reaches a target, bracketed
// by values whose flights succeed and checked on its own flight.

#include "apogee/case/sizing.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/core/roots.hpp"
#include "apogee/core/scalar_search.hpp"

namespace apogee {

double strategy_apogee(const CaseSpec& c, Strategy strategy) {
  const CaseResult r = solve_case(c, {}, StrategySet::of({strategy}), true);
  const StrategyOutcome* o = r[strategy];
  if (!o)
    throw PhysicsError(fmt::format("{} needs a motor (engine.thrust_curve)", info(strategy).title));
  if (o->status() != StrategyStatus::kOk)
    throw PhysicsError(o->error());
  return o->apogee_m();
}

namespace {

struct Probe {
  double x, f;  // the leaf's value, the apogee minus the target there
};

// Where the strategy fails at a value: no probe there.
struct ProbeFailure {
  double x;
  std::string message;
};

// The probes of one sizing run.
class Sizer {
 public:
  Sizer(const std::function<CaseSpec(double)>& case_at, Strategy strategy, std::string path,
        double target, double lo, double hi, SizingResult& r)
      : case_at_(case_at),
        strategy_(strategy),
        path_(std::move(path)),
        target_(target),
        lo_(lo),
        hi_(hi),
        r_(r) {}

  //! The apogee's excess over the target at x. @throw ProbeFailure where the strategy fails.
  double excess(double x) {
    ++r_.evaluations;
    try {
      return strategy_apogee(case_at_(x), strategy_) - target_;
    } catch (const PhysicsError& e) {
      throw ProbeFailure{x, e.what()};
    } catch (const SpecError& e) {  // the value breaks a rule of its leaf (or one it derives)
      throw ProbeFailure{x, e.what()};
    }
  }
  Probe probe(double x) { return {x, excess(x)}; }
  //! The probe at x, or nothing (and the failure kept) where the strategy fails.
  std::optional<Probe> try_probe(double x) {
    try {
      return probe(x);
    } catch (const ProbeFailure& f) {
      failure_ = f;
      return std::nullopt;
    }
  }
  //! Two successful probes a and b: the nominal value and its double, or its half.
  std::pair<Probe, Probe> first_pair(double x0) {
    const Probe a = probe(x0);
    for (const double x : {std::min(hi_, 2.0 * x0), std::max(lo_, 0.5 * x0), far_bound(x0)}) {
      if (x == x0)
        continue;
      if (const auto b = try_probe(x))
        return {a, *b};
    }
    throw ProbeFailure{failure_ ? failure_->x : x0,
                       failure_ ? failure_->message : "no second value within the bounds"};
  }
  //! From a and b on one side of the target, the next value towards it by factors of 2 until
  //! the sign changes: the bracket, ordered. Where the apogee turns back on the way (it moves
  //! away from the target again: a peak or a valley around the closest probe), the bracket
  //! beyond the turn (over_turn). Throws ProbeFailure or PhysicsError (out of reach).
  std::pair<Probe, Probe> bracket(Probe a, Probe b) {
    r_.apogee_grows = (b.f >= a.f) == (b.x > a.x);
    const bool up = (a.f < 0.0) == r_.apogee_grows;
    if ((b.x > a.x) != up)
      std::swap(a, b);
    while ((a.f < 0.0) == (b.f < 0.0) && b.f != 0.0) {
      const double next = up ? std::min(hi_, 2.0 * b.x) : std::max(lo_, 0.5 * b.x);
      if (next == b.x)
        throw PhysicsError(beyond_bounds(b));
      const Probe c = probe(next);
      if ((c.f < 0.0) == (b.f < 0.0) && std::abs(c.f) > std::abs(b.f))
        return over_turn(a, b, c);
      a = b;
      b = c;
    }
    if (b.x < a.x)
      std::swap(a, b);
    return {a, b};
  }
  //! The walk a, b, c turned back at b: the apogee's peak (the target above) or valley (below)
  //! between a and c, searched by maximize_bounded; when it passes the target, the bracket
  //! between it and a (the side the walk came from, where the apogee kept its trend), ordered.
  //! @throw PhysicsError when even the peak (valley) does not reach (pass) the target.
  std::pair<Probe, Probe> over_turn(const Probe& a, const Probe& b, const Probe& c) {
    const double side = b.f < 0.0 ? 1.0 : -1.0;
    const ScalarOptimum o = maximize_bounded([&](double x) { return side * excess(x); },
                                             std::min(a.x, c.x), std::max(a.x, c.x), b.x);
    const Probe e{o.x, side * o.f};
    if ((e.f < 0.0) == (b.f < 0.0) && e.f != 0.0) {
      throw PhysicsError(fmt::format(
          "the target apogee {:.6g} m is {} with {} in [{:.6g}, {:.6g}]: {} apogee {} {:.6g} m "
          "at {:.6g} and moves away from the target on both sides",
          target_, e.f < 0.0 ? "out of reach" : "exceeded over the whole range", path_, lo_, hi_,
          info(strategy_).title, e.f < 0.0 ? "peaks at" : "is lowest,", e.f + target_, e.x));
    }
    return e.x < a.x ? std::pair{e, a} : std::pair{a, e};
  }
  //! Why no value in [lo, hi] reaches the target, the last probe on a bound.
  std::string beyond_bounds(const Probe& last) const {
    return fmt::format(
        "the target apogee {:.6g} m is {} with {} in [{:.6g}, {:.6g}]: {} apogee is {:.6g} m at "
        "{:.6g} (widen --bounds)",
        target_, last.f < 0.0 ? "out of reach" : "exceeded over the whole range", path_, lo_, hi_,
        info(strategy_).title, last.f + target_, last.x);
  }

 private:
  double far_bound(double x) const { return hi_ - x > x - lo_ ? hi_ : lo_; }

  const std::function<CaseSpec(double)>& case_at_;
  Strategy strategy_;
  std::string path_;
  double target_, lo_, hi_;
  SizingResult& r_;
  std::optional<ProbeFailure> failure_;
};

}  // namespace

SizingResult size_for_apogee(const std::function<CaseSpec(double)>& case_at, Strategy strategy,
                             const std::string& path, double nominal, double target, double lo,
                             double hi) {
  if (!(lo > 0.0 && lo < hi && std::isfinite(hi) && target > 0.0 && std::isfinite(target))) {
    throw UsageError(fmt::format(
        "sizing needs 0 < LO < HI, HI finite and a target > 0, got [{:.6g}, {:.6g}], {:.6g} m", lo,
        hi, target));
  }
  SizingResult r;
  r.strategy = strategy;
  Sizer sizer(case_at, strategy, path, target, lo, hi, r);
  try {
    const auto [first, second] = sizer.first_pair(std::clamp(nominal, lo, hi));
    const auto [a, b] = sizer.bracket(first, second);
    r.value = solve_bracketed([&](double x) { return sizer.excess(x); }, a.x, b.x, a.f, b.f).root();
    r.apogee_m = sizer.excess(r.value) + target;
    if (!(std::abs(r.apogee_m - target) <= kSizingTolerance * target)) {
      r.error = fmt::format(
          "no value of {} flies to the target apogee {:.6g} m: the apogee jumps between {:.9g} "
          "({:.6g} m) and {:.9g} ({:.6g} m), and is {:.6g} m at {:.9g}",
          path, target, a.x, a.f + target, b.x, b.f + target, r.apogee_m, r.value);
    }
  } catch (const ProbeFailure& f) {
    r.error =
        fmt::format("at {} = {:.9g} {} fails: {}", path, f.x, info(strategy).title, f.message);
  } catch (const PhysicsError& e) {
    r.error = e.what();
  }
  return r;
}

}  // namespace apogee

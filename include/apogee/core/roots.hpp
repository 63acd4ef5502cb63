#pragma once
// The one bracketing root finder of apogee: Boost.Math's TOMS 748 (Alefeld, Potra and Shi 1995)
// with the bracket checked first and ONE precision for every root the library solves.
//
// Precision: the final bracket [lower, upper] satisfies
//   upper - lower <= 2^(1 - kRootBits) * min(|lower|, |upper|)   (Boost's eps_tolerance),
// i.e. with kRootBits = 50 a relative width of 2^-49 = 1.8e-15, about 8 ulp of a double. That is
// at the round-off of every function solved here (an apogee derivative, a velocity on a closed
// form, an event time on an interpolant), so a coarser tolerance would only add its own error;
// TOMS 748 converges superlinearly, so the last digits cost one or two evaluations. The one
// exception is a root at exactly 0, which no relative tolerance reaches: the search then stops
// after kRootMaxIterations with the bracket it has (still a valid bracket).
//
// Usage:
//   const RootBracket r = solve_bracketed(f, lo, hi);       // evaluates f(lo), f(hi)
//   const RootBracket r = solve_bracketed(f, lo, hi, f_lo, f_hi);  // ends already known
//   r.root()  // the midpoint of the final bracket
// A bracket that does not straddle a sign change (or where f is not finite) is reported by
// bracket_problem() and makes solve_bracketed throw PhysicsError with that text.

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <boost/math/tools/roots.hpp>

#include "apogee/core/error.hpp"
#include "apogee/core/message_text.hpp"

namespace apogee {

//! Bits of relative precision of every root (see the header comment): 2^-49 = 1.8e-15.
inline constexpr int kRootBits = 50;
//! Evaluation budget of one root search; TOMS 748 needs about 10 on the functions solved here.
inline constexpr std::uintmax_t kRootMaxIterations = 200;

//! The final bracket of a root search: f changes sign (or vanishes) in [lower, upper].
struct RootBracket {
  double lower = 0.0;
  double upper = 0.0;
  int evaluations = 0;  //!< evaluations of f by the search (without the two ends when given)
  double root() const { return 0.5 * (lower + upper); }  //!< midpoint of the bracket
};

//! Why [lo, hi] with f(lo) = f_lo, f(hi) = f_hi is no bracket of a root, or nothing if it is.
//! A zero at an end counts as a bracket.
inline std::optional<std::string> bracket_problem(double lo, double hi, double f_lo, double f_hi) {
  if (!(std::isfinite(lo) && std::isfinite(hi))) {
    return fmt::format("the bracket [{}, {}] is not finite", value_text(lo), value_text(hi));
  }
  if (!(std::isfinite(f_lo) && std::isfinite(f_hi))) {
    return fmt::format(
        "the function is not finite at an end of the bracket [{}, {}] (f is {} at {} and {} "
        "at {})",
        lo, hi, value_text(f_lo), lo, value_text(f_hi), hi);
  }
  if (f_lo != 0.0 && f_hi != 0.0 && (f_lo > 0.0) == (f_hi > 0.0)) {
    return fmt::format("no sign change in [{}, {}] (f = {} and {})", lo, hi, f_lo, f_hi);
  }
  return std::nullopt;
}

//! Root of f in [lo, hi] (lo < hi) given f(lo) = f_lo and f(hi) = f_hi, to kRootBits.
//! @throw PhysicsError if bracket_problem() finds no bracket.
template <class F>
RootBracket solve_bracketed(F&& f, double lo, double hi, double f_lo, double f_hi) {
  if (const auto problem = bracket_problem(lo, hi, f_lo, f_hi)) {
    throw PhysicsError(*problem);
  }
  if (f_lo == 0.0) {
    return {lo, lo, 0};
  }
  if (f_hi == 0.0) {
    return {hi, hi, 0};
  }
  std::uintmax_t iterations = kRootMaxIterations;
  const auto [a, b] = boost::math::tools::toms748_solve(
      f, lo, hi, f_lo, f_hi, boost::math::tools::eps_tolerance<double>(kRootBits), iterations);
  if (std::isfinite(a) && std::isfinite(b))
    return {a, b, static_cast<int>(iterations)};
  // TOMS 748's interpolation multiplies and divides values of f: for values near the range of
  // doubles (1e302 at an end of a bracket 1e151 wide) they overflow, and its bracket comes back
  // not a number. Bisection only compares signs: it cannot overflow (about 60 steps more).
  double x0 = lo, x1 = hi;
  const bool rising = f_lo < 0.0;
  int evaluations = static_cast<int>(iterations);
  boost::math::tools::eps_tolerance<double> close_enough(kRootBits);
  while (!close_enough(x0, x1) && evaluations < 4 * static_cast<int>(kRootMaxIterations)) {
    const double mid = x0 + 0.5 * (x1 - x0);
    if (!(mid > x0 && mid < x1))
      break;
    const double f_mid = f(mid);
    ++evaluations;
    if (f_mid == 0.0)
      return {mid, mid, evaluations};
    if (!std::isfinite(f_mid))
      throw PhysicsError(fmt::format("the function is {} at {} inside the bracket [{}, {}]",
                                     value_text(f_mid), mid, lo, hi));
    ((f_mid < 0.0) == rising ? x0 : x1) = mid;
  }
  return {x0, x1, evaluations};
}

//! As above, evaluating f at both ends first (they count in `evaluations`).
template <class F>
RootBracket solve_bracketed(F&& f, double lo, double hi) {
  const double f_lo = f(lo);
  const double f_hi = f(hi);
  RootBracket r = solve_bracketed(f, lo, hi, f_lo, f_hi);
  r.evaluations += 2;
  return r;
}

}  // namespace apogee

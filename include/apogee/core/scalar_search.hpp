#pragma once
// One-dimensional searches: NLopt's bounded maximisation and a bracketing root finder.

#include <functional>
#include <string>

namespace apogee {

//! Result of a bounded scalar maximisation (Ceres-style summary: no throwing on non-convergence).
struct ScalarOptimum {
  double x = 0.0;       //!< argmax
  double f = 0.0;       //!< maximum found
  int evaluations = 0;  //!< objective evaluations
  int nlopt_code = 0;   //!< NLopt's nlopt_result
  std::string status;   //!< NLopt's result in words (nlopt_result_text)
  bool at_lower_bound = false;
  bool at_upper_bound = false;
  bool on_bound() const { return at_lower_bound || at_upper_bound; }
  bool converged() const { return nlopt_code > 0; }
};

//! NLopt's result code in words; the one place where codes are mapped to text.
std::string nlopt_result_text(int code);

//! Settings of the bounded search.
struct SearchSettings {
  double xtol_rel = 1e-9;     //!< relative tolerance on x (NLopt xtol_rel)
  int max_evaluations = 500;  //!< NLopt maxeval
};

//! Maximises f over [lo, hi] (0 < lo < hi) with NLopt's LN_BOBYQA, searching in ln x so that
//! the relative tolerance is uniform; starts from x0 (clamped into the bounds).
//! An optimum within a relative 1e-6 of a bound is flagged as on that bound.
ScalarOptimum maximize_bounded(const std::function<double(double)>& f, double lo, double hi,
                               double x0, const SearchSettings& settings = {});

//! A smooth objective's value and its derivative at one x.
struct ValueAndSlope {
  double value = 0.0;
  double slope = 0.0;  //!< df/dx
};

//! The same search for a smooth f whose derivative is known: NLopt's LD_LBFGS (bounded) in
//! ln x. Near the optimum the gradient still locates x where the values no longer can (they
//! differ by round-off there), so it converges in a few evaluations to a far tighter x.
//! When LD_LBFGS fails (a slope that is not finite, or one round-off makes inconsistent with a
//! very flat f), maximize_bounded continues on the values alone from the best point seen; the
//! status says so.
ScalarOptimum maximize_bounded_smooth(const std::function<ValueAndSlope(double)>& f, double lo,
                                      double hi, double x0, const SearchSettings& settings = {});

//! maximize_bounded_smooth from a start x0 near the optimum: within [x0 / spread, x0 spread]
//! (inside [lo, hi]), since LD_LBFGS's first step runs to a bound and a near bound saves it
//! evaluations. An optimum on such a bound (not lo or hi) is searched again from there with the
//! spread squared, until it is inside or on lo or hi (the evaluations add up; the budget
//! settings.max_evaluations holds for each search). @throw std::invalid_argument unless
//! spread > 1.
ScalarOptimum maximize_bounded_smooth_near(const std::function<ValueAndSlope(double)>& f, double lo,
                                           double hi, double x0, double spread,
                                           const SearchSettings& settings = {});

//! Result of a bracketing root search.
struct ScalarRoot {
  bool found = false;
  double x = 0.0;
  int evaluations = 0;
  std::string message;  //!< why no root was found, empty when found
};

//! Root of f in [lo, hi] by solve_bracketed (roots.hpp: TOMS 748 to kRootBits, 1.8e-15 relative
//! in x). Needs f(lo) and f(hi) of opposite signs (or one of them 0); otherwise reports
//! found = false with bracket_problem()'s message.
ScalarRoot find_root_bracketed(const std::function<double(double)>& f, double lo, double hi);
//! As above with f(lo) = f_lo and f(hi) = f_hi already known (they are not evaluated again and
//! do not count in `evaluations`).
ScalarRoot find_root_bracketed(const std::function<double(double)>& f, double lo, double hi,
                               double f_lo, double f_hi);

//! Root of a derivative f where it falls through zero (a maximum of its integral) nearest to
//! the guess x0 in [lo, hi]: the bracket is grown geometrically from x0 (first by the factor
//! `growth`, then by its square, its fourth power...) until f changes sign from + to -, then
//! refined as find_root_bracketed. A good x0 (an estimate of the root) and a small
//! growth make a tight bracket and few evaluations; a poor one still finds the root.
ScalarRoot find_descending_root_near(const std::function<double(double)>& f, double lo, double hi,
                                     double x0, double growth = 1.25);

}  // namespace apogee

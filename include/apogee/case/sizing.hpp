#pragma once
// How big the rocket must be (README "Dispersion and sizing", docs/dispersion.md): the value of
// one spec leaf at which a strategy's optimal apogee reaches a target.

#include <functional>
#include <string>

#include "apogee/case/case_solver.hpp"

namespace apogee {

//! Sizing: the value of one spec leaf at which a strategy's optimal apogee reaches a target.
struct SizingResult {
  Strategy strategy = Strategy::kConstantQ;
  double value = 0;          //!< of the leaf
  double apogee_m = 0;       //!< the optimal apogee there (the target, to the root's tolerance)
  bool apogee_grows = true;  //!< with the leaf: then `value` is the smallest that reaches it
  bool on_bound = false;     //!< the target is exceeded up to a bound: `value` is that bound
  int evaluations = 0;       //!< optima computed
};
//! The optimal apogee of `strategy` (constant_q, constant_mdot or optimal) on a case.
//! @throw PhysicsError when the strategy fails or is infeasible within the spec's limits.
double optimal_apogee(const CaseSpec& c, Strategy strategy);
//! Bracketed root (TOMS 748) of optimal_apogee(x) - target over x in [lo, hi], the bracket grown
//! from `nominal` by factors of 2; `case_at(x)` is the case with the leaf at x (Spec::sample).
//! @throw PhysicsError (exit 3) when the target is out of reach within [lo, hi], naming the
//! apogees at the ends.
//! `path` names the leaf in messages.
SizingResult size_for_apogee(const std::function<CaseSpec(double)>& case_at, Strategy strategy,
                             const std::string& path, double nominal, double target_apogee_m,
                             double lo, double hi);

}  // namespace apogee

#pragma once
// How big the rocket must be (docs/reference/dispersion.md, docs/theory/dispersion.md): the value
// of one spec leaf at which a strategy's apogee reaches a target.

#include <functional>
#include <optional>
#include <string>

#include "apogee/case/case_solver.hpp"

namespace apogee {

//! How close (relative) the apogee at a sized value must be to the target: the value is
//! reported only when its own flight is checked to reach the target so closely. The apogee is
//! smooth in the leaf, and the root is solved to round-off, so a wider gap means the apogee
//! jumps there (e.g. where the strategy starts to fail) and there is no root.
inline constexpr double kSizingTolerance = 1e-6;

//! Sizing: the value of one spec leaf at which a strategy's apogee reaches a target.
struct SizingResult {
  Strategy strategy = Strategy::kConstantQ;
  std::string error;         //!< why the strategy has no value; empty: it has one
  double value = 0;          //!< of the leaf
  double apogee_m = 0;       //!< the apogee there: the target within kSizingTolerance
  bool apogee_grows = true;  //!< with the leaf: then `value` is the smallest that reaches it
  int evaluations = 0;       //!< apogees computed (each an optimum, or the motor's flight)
  bool ok() const { return error.empty(); }
};

//! The apogee `strategy` answers with on a case: the optimum of constant q, constant flow and
//! the optimal program; the motor as it is for the thrust curve (ballast to a target).
//! @throw PhysicsError when the strategy fails or is infeasible within the spec's limits.
double strategy_apogee(const CaseSpec& c, Strategy strategy);

//! The root of strategy_apogee(x) - target over x in [lo, hi]: from `nominal` and a second
//! probe (2x, x/2), walking by factors of 2 towards the target until the sign changes, then
//! TOMS 748. Where the apogee turns back on the way (it rises and then falls, as with the dry
//! mass of a light rocket, which drag slows more), its peak (or valley) between the probes
//! around the turn is found by maximize_bounded, and the root is sought between it and the
//! probes the walk came from. Only values whose flight succeeds bracket the root, and the
//! apogee at the root is checked to be the target within kSizingTolerance. `case_at(x)` is the
//! case with the leaf at x (Spec::sample); `path` names the leaf in messages.
//! @return the value, or the error: the target out of reach in [lo, hi] (the apogee at the
//! bound reached, or the peak that falls short), exceeded over the whole of it, a value at which
//! the strategy fails (or the value breaks its leaf's rule: case_at's SpecError), or an apogee
//! that jumps over the target.
//! @throw UsageError unless 0 < lo < hi, hi finite and the target > 0.
SizingResult size_for_apogee(const std::function<CaseSpec(double)>& case_at, Strategy strategy,
                             const std::string& path, double nominal, double target_apogee_m,
                             double lo, double hi);

}  // namespace apogee

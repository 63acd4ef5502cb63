// Sizing (case/sizing.hpp): the value of a leaf at which a strategy's apogee reaches a target,
// against a bisection written here; a leaf the apogee falls with, an unreachable or everywhere
// exceeded target, and values where the strategy fails or the apogee jumps: no root.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "apogee/case/sizing.hpp"
#include "apogee/core/error.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/paper/optimum.hpp"

namespace apogee {
namespace {

Spec paper_spec(double r) {
  return Spec::paper_default({"vehicle.mass_ratio=" + std::to_string(r)});
}

TEST(Sizing, ConstantQMassRatioForFortyKilometresAgainstABisection) {
  // The paper's case: the mass ratio at which the constant-q optimum reaches 40 km, against a
  // bisection written here on optimize_constant_q (60 halvings of [2, 8]: 5e-18 wide).
  const Spec spec = paper_spec(6);
  auto case_at = [&](double r) { return spec.sample({{"vehicle.mass_ratio", r}}, "test").spec; };
  const SizingResult s = size_for_apogee(case_at, Strategy::kConstantQ, "vehicle.mass_ratio", 6.0,
                                         40000.0, 1.001, 1000);
  ASSERT_TRUE(s.ok()) << s.error;
  auto h = [&](double r) {
    const CaseSpec c = case_at(r);
    return optimize_constant_q(c.paper_model(), c.solver).trajectory.apogee_m - 40000.0;
  };
  double lo = 2, hi = 8;
  for (int i = 0; i < 60; ++i)
    (h(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  std::printf("r for 40 km: %.12f (bisection %.12f), %d optima\n", s.value, lo, s.evaluations);
  EXPECT_NEAR(s.value, lo, 1e-6 * lo);
  EXPECT_NEAR(s.apogee_m, 40000.0, 1e-6 * 40000.0);
  EXPECT_TRUE(s.apogee_grows);
}

TEST(Sizing, ADiameterTheApogeeFallsWithAndAnUnreachableTarget) {
  // The apogee falls as the diameter grows: the root is the largest diameter that reaches the
  // target, and a larger one falls short. A target beyond the impulsive limit of the bounds is
  // out of reach: the strategy fails, naming the apogee at the bound.
  const Spec spec = paper_spec(6);
  auto case_at = [&](double d) { return spec.sample({{"vehicle.diameter_m", d}}, "test").spec; };
  const SizingResult s = size_for_apogee(case_at, Strategy::kConstantMdot, "vehicle.diameter_m",
                                         0.3, 40000.0, 0.01, 3);
  ASSERT_TRUE(s.ok()) << s.error;
  EXPECT_FALSE(s.apogee_grows);
  EXPECT_NEAR(s.apogee_m, 40000.0, kSizingTolerance * 40000.0);
  EXPECT_LT(strategy_apogee(case_at(1.01 * s.value), Strategy::kConstantMdot), 40000.0);
  const SizingResult far =
      size_for_apogee(case_at, Strategy::kConstantQ, "vehicle.diameter_m", 0.3, 1e9, 0.01, 3);
  EXPECT_FALSE(far.ok());
  EXPECT_NE(far.error.find("out of reach"), std::string::npos) << far.error;
}

TEST(Sizing, ATargetExceededOverTheWholeRangeHasNoValue) {
  // Every mass ratio in [5, 10] flies above 40 km (the root is 3.6): no value in the bounds
  // flies to the target, so none is reported (the bound is no answer: it flies higher).
  const Spec spec = paper_spec(6);
  auto ratio_at = [&](double r) { return spec.sample({{"vehicle.mass_ratio", r}}, "test").spec; };
  const SizingResult inside = size_for_apogee(ratio_at, Strategy::kConstantQ, "vehicle.mass_ratio",
                                              6.0, 40000.0, 1.001, 1000);
  const SizingResult on_hi = size_for_apogee(ratio_at, Strategy::kConstantQ, "vehicle.mass_ratio",
                                             6.0, 40000.0, 1.001, 6.0);
  ASSERT_TRUE(inside.ok() && on_hi.ok()) << inside.error << on_hi.error;
  EXPECT_NEAR(on_hi.value, inside.value, 1e-9 * inside.value);  // probed inwards from the bound
  const SizingResult above = size_for_apogee(ratio_at, Strategy::kConstantQ, "vehicle.mass_ratio",
                                             6.0, 40000.0, 5.0, 10.0);
  EXPECT_FALSE(above.ok());
  EXPECT_NE(above.error.find("exceeded over the whole range"), std::string::npos) << above.error;
}

TEST(Sizing, ValuesWhereTheStrategyFailsNeverBracketTheRoot) {
  // The strategy fails above r = 7 (as a flight past a model's range would): from the nominal
  // 6 the probe at 12 fails, the one at 3 flies, and the root is the bisection's, not the edge
  // of the failing values (where a failure read as an apogee of 0 once put the "root").
  const Spec spec = paper_spec(6);
  auto ratio_at = [&](double r) {
    if (r > 7.0)
      throw PhysicsError("a stand-in failure above r = 7");
    return spec.sample({{"vehicle.mass_ratio", r}}, "test").spec;
  };
  const SizingResult s = size_for_apogee(ratio_at, Strategy::kConstantQ, "vehicle.mass_ratio", 6.0,
                                         40000.0, 1.001, 1000);
  ASSERT_TRUE(s.ok()) << s.error;
  auto h = [&](double r) { return strategy_apogee(ratio_at(r), Strategy::kConstantQ) - 40000.0; };
  double lo = 2, hi = 7;
  for (int i = 0; i < 60; ++i)
    (h(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(s.value, lo, 1e-6 * lo);
  // A target only the failing values could reach: the strategy fails, naming where.
  const SizingResult beyond = size_for_apogee(ratio_at, Strategy::kConstantQ, "vehicle.mass_ratio",
                                              6.0, 70000.0, 1.001, 1000);
  EXPECT_FALSE(beyond.ok());
  EXPECT_NE(beyond.error.find("stand-in failure"), std::string::npos) << beyond.error;
}

TEST(Sizing, AnApogeeThatJumpsAcrossTheTargetHasNoRoot) {
  // The case jumps from r to r + 2 at r = 4: the apogee leaps over 40 km there (about 35.4 km
  // below, 49.8 km above), so the bracket closes on the jump and the check of the flight at the
  // answer refuses it instead of reporting a value that does not fly to the target.
  const Spec spec = paper_spec(6);
  auto jumping = [&](double r) {
    return spec.sample({{"vehicle.mass_ratio", r < 4.0 ? r : r + 2.0}}, "test").spec;
  };
  const SizingResult s = size_for_apogee(jumping, Strategy::kConstantQ, "vehicle.mass_ratio", 3.0,
                                         40000.0, 1.001, 1000);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.error.find("jumps"), std::string::npos) << s.error;
}

}  // namespace
}  // namespace apogee

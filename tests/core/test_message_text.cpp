// Numbers in messages (core/message_text.hpp) and the root finder's words for what is not a
// number (core/roots.hpp): no message prints fmt's "nan" or "inf"; a bracket whose values
// overflow TOMS 748's interpolation is solved by bisection.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "apogee/core/message_text.hpp"
#include "apogee/core/roots.hpp"

namespace apogee {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(MessageText, NonFiniteNumbersAreWords) {
  EXPECT_EQ(value_text(2.5), "2.5");
  EXPECT_EQ(value_text(-kNaN), "not a number");
  EXPECT_EQ(value_text(kInf), "+infinite");
  EXPECT_EQ(value_text(-kInf), "-infinite");
  EXPECT_EQ(quantity_text(800, "kg"), "800 kg");
  EXPECT_EQ(quantity_text(kNaN, "kg"), "not a number");
}

TEST(MessageText, ABracketWithoutFiniteEndsSaysWhich) {
  const std::string p = *bracket_problem(1.0, 2.0, -kNaN, 3.0);
  EXPECT_EQ(p,
            "the function is not finite at an end of the bracket [1, 2] (f is not a number at "
            "1 and 3 at 2)");
  EXPECT_EQ(p.find("nan"), std::string::npos);
  EXPECT_EQ(*bracket_problem(kNaN, 2.0, 1.0, -1.0), "the bracket [not a number, 2] is not finite");
}

TEST(Roots, ValuesNearTheRangeOfDoublesAreSolvedByBisection) {
  // The singular surface of a jet at 3.8e151 m/s (a chamber at 1e300 K): G(v) = 7848 at 0 and
  // -1e302 at 5.3e151; TOMS 748's interpolation overflowed and returned not a number (the
  // optimal program's boost speed printed as -nan). The root of the same shape, 7848 - K v^2
  // with K = 0.0374: sqrt(7848 / 0.0374) = 458.1 m/s, to the root finder's precision.
  const double K = 0.0374268, top = 5.3e151;
  auto G = [&](double v) { return 7848.0 - K * v * v * (1.0 + v / 3.8e151); };
  const RootBracket r = solve_bracketed(G, 0.0, top);
  ASSERT_TRUE(std::isfinite(r.root()));
  EXPECT_NEAR(r.root(), std::sqrt(7848.0 / K), 1e-12 * std::sqrt(7848.0 / K));
}

}  // namespace
}  // namespace apogee

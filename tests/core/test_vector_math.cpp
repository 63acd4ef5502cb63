// exp and log of arrays (core/vector_math.hpp): glibc's libmvec where the build has it. Its
// results against std::exp and std::log (glibc's scalar functions, within 1 ulp of correctly
// rounded), element by element, at every array length (the pairs and the odd tail), in place,
// and at the values where the functions leave the finite range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "apogee/core/vector_math.hpp"

namespace apogee {
namespace {

// Distance in units in the last place between two finite doubles: their bit patterns mapped
// to one monotone unsigned scale (negative values below positive ones), then subtracted.
std::uint64_t ulps(double a, double b) {
  const auto ordered = [](double x) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &x, sizeof x);
    constexpr std::uint64_t kSign = std::uint64_t{1} << 63;
    return (bits & kSign) != 0 ? ~bits : bits | kSign;
  };
  const std::uint64_t ia = ordered(a), ib = ordered(b);
  return ia > ib ? ia - ib : ib - ia;
}

// The build uses libmvec exactly when CMake found it (no silent fallback).
TEST(VectorMath, UsesLibmvecWhereTheBuildFoundIt) {
  EXPECT_EQ(vector_math_uses_libmvec(), static_cast<bool>(APOGEE_BUILD_HAS_LIBMVEC));
  EXPECT_EQ(ulps(1.0, std::nextafter(1.0, 2.0)), 1u);
  EXPECT_EQ(ulps(-0.0, 0.0), 1u);
  EXPECT_EQ(
      ulps(-std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::denorm_min()),
      3u);
}

// glibc's libmvec page (sourceware.org/glibc/wiki/libmvec) states its functions were tested
// against 4 ulp; measured here against the scalar functions: 3 ulp (exp), 1 ulp (log). Held to
// 4 ulp of std::exp and std::log: exp on [-745, 709], log on [e^-700, e^700] and at the
// smallest subnormals and the largest doubles; about 37,000 random draws each.
TEST(VectorMath, EachIsWithinFourUlpOfTheScalarFunctions) {
  RecordProperty("libmvec", vector_math_uses_libmvec() ? "yes" : "no");
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> exp_arg(-745.0, 709.0), log_exp(-700.0, 700.0);
  for (const std::size_t n : {0, 1, 2, 3, 20, 31}) {
    for (int draw = 0; draw < 20000 / 31 + 1; ++draw) {
      std::vector<double> x(n), y(n);
      for (double& v : x)
        v = exp_arg(generator);
      exp_each(x.data(), y.data(), n);
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_LE(ulps(y[i], std::exp(x[i])), 4u) << "exp(" << x[i] << "), n = " << n;
      for (double& v : x)
        v = std::exp(log_exp(generator));
      y = x;
      log_each(y.data(), y.data(), n);  // in place
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_LE(ulps(y[i], std::log(x[i])), 4u) << "log(" << x[i] << "), n = " << n;
    }
  }
  std::vector<double> edges{5e-324, 1e-320, 2.3e-308, 1.7e308, std::nextafter(1.0, 0.0), 1.0};
  std::vector<double> logs(edges.size());
  log_each(edges.data(), logs.data(), edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i)
    EXPECT_LE(ulps(logs[i], std::log(edges[i])), 4u) << "log(" << edges[i] << ")";
}

// Beyond the finite range the results are the scalar functions' (IEEE 754): exp overflows to
// inf and underflows to 0, log(0) = -inf, log(x < 0) and NaN in give NaN.
TEST(VectorMath, EachKeepsTheLimitsOfTheScalarFunctions) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x{-inf, inf, -800.0, 800.0, 0.0, nan, 5e-324};
  std::vector<double> y(x.size());
  exp_each(x.data(), y.data(), x.size());
  EXPECT_EQ(y[0], 0.0);
  EXPECT_EQ(y[1], inf);
  EXPECT_EQ(y[2], 0.0);
  EXPECT_EQ(y[3], inf);
  EXPECT_EQ(y[4], 1.0);
  EXPECT_TRUE(std::isnan(y[5]));
  EXPECT_EQ(y[6], 1.0);
  x = {0.0, -1.0, inf, nan, 5e-324, 1.0};
  y.resize(x.size());
  log_each(x.data(), y.data(), x.size());
  EXPECT_EQ(y[0], -inf);
  EXPECT_TRUE(std::isnan(y[1]));
  EXPECT_EQ(y[2], inf);
  EXPECT_TRUE(std::isnan(y[3]));
  EXPECT_NEAR(y[4], std::log(5e-324), 1e-12);
  EXPECT_EQ(y[5], 0.0);
}

}  // namespace
}  // namespace apogee

// The U.S. Standard Atmosphere 1976 (src/models/us1976.cpp) against the standard's Table I, to the
// table's digits, in every layer and above 86 km; continuity at the layer boundaries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "apogee/core/error.hpp"
#include "apogee/models/us1976.hpp"

namespace apogee {
namespace {

// One row of Table I (geometric altitude): the value as printed and one unit of its last digit.
struct Printed {
  double value, unit;
};
struct Row {
  double z_m;
  Printed T_K, p_Pa, rho_kg_m3;
};

// U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I, geometric altitudes.
const Row kTable[] = {
    {0, {288.150, 1e-3}, {1.01325e5, 1e0}, {1.2250, 1e-4}},
    {5000, {255.676, 1e-3}, {5.4048e4, 1e0}, {7.3643e-1, 1e-5}},
    {10000, {223.252, 1e-3}, {2.6500e4, 1e0}, {4.1351e-1, 1e-5}},
    {11000, {216.774, 1e-3}, {2.2700e4, 1e0}, {3.6480e-1, 1e-5}},
    {15000, {216.650, 1e-3}, {1.2111e4, 1e0}, {1.9476e-1, 1e-5}},
    {20000, {216.650, 1e-3}, {5.5293e3, 1e-1}, {8.8910e-2, 1e-6}},
    {25000, {221.552, 1e-3}, {2.5492e3, 1e-1}, {4.0084e-2, 1e-6}},
    {30000, {226.509, 1e-3}, {1.1970e3, 1e-1}, {1.8410e-2, 1e-6}},
    {32000, {228.490, 1e-3}, {8.8906e2, 1e-2}, {1.3555e-2, 1e-6}},
    {40000, {250.350, 1e-3}, {2.8714e2, 1e-2}, {3.9957e-3, 1e-7}},
    {50000, {270.650, 1e-3}, {7.9779e1, 1e-3}, {1.0269e-3, 1e-7}},
    {60000, {247.021, 1e-3}, {2.1958e1, 1e-3}, {3.0968e-4, 1e-8}},
    {70000, {219.585, 1e-3}, {5.2209e0, 1e-4}, {8.2829e-5, 1e-9}},
    {80000, {198.639, 1e-3}, {1.0524e0, 1e-4}, {1.8458e-5, 1e-9}},
    {86000, {186.87, 1e-2}, {3.7338e-1, 1e-5}, {6.958e-6, 1e-9}},
    {90000, {186.87, 1e-2}, {1.8359e-1, 1e-5}, {3.416e-6, 1e-9}},
    {95000, {188.42, 1e-2}, {7.5966e-2, 1e-6}, {1.393e-6, 1e-9}},
    {100000, {195.08, 1e-2}, {3.2011e-2, 1e-6}, {5.604e-7, 1e-10}},
    {110000, {240.00, 1e-2}, {7.1042e-3, 1e-7}, {9.708e-8, 1e-11}},
    {120000, {360.00, 1e-2}, {2.5382e-3, 1e-7}, {2.222e-8, 1e-11}},
    {150000, {634.39, 1e-2}, {4.5422e-4, 1e-8}, {2.076e-9, 1e-12}},
    {200000, {854.56, 1e-2}, {8.4736e-5, 1e-9}, {2.541e-10, 1e-13}},
    {300000, {976.01, 1e-2}, {8.7704e-6, 1e-10}, {1.916e-11, 1e-14}},
    {500000, {999.24, 1e-2}, {3.0236e-7, 1e-11}, {5.215e-13, 1e-16}},
    {1000000, {1000.00, 1e-2}, {7.5138e-9, 1e-13}, {3.561e-15, 1e-18}},
};

TEST(Us1976, MatchesTableOneToItsDigits) {
  // Within one unit of the last printed digit (the standard rounds its own computation).
  for (const Row& r : kTable) {
    SCOPED_TRACE(::testing::Message() << "z = " << r.z_m << " m");
    const AirState a = us1976_air(r.z_m);
    EXPECT_NEAR(a.temperature_K, r.T_K.value, r.T_K.unit);
    EXPECT_NEAR(a.pressure_Pa, r.p_Pa.value, r.p_Pa.unit);
    EXPECT_NEAR(a.density_kg_m3, r.rho_kg_m3.value, r.rho_kg_m3.unit);
  }
}

TEST(Us1976, SpeedOfSoundMatchesTheStandard) {
  // Table I: C_s = 340.29 m/s at sea level, 295.07 at 20 km, 274.10 at 86 km.
  EXPECT_NEAR(us1976_air(0).speed_of_sound_m_s, 340.29, 0.01);
  EXPECT_NEAR(us1976_air(20000).speed_of_sound_m_s, 295.07, 0.01);
  EXPECT_NEAR(us1976_air(85999.0).speed_of_sound_m_s, 274.10, 0.01);
}

TEST(Us1976, ContinuousAtLayerBoundaries) {
  // Layer bases at geopotential 11, 20, 32, 47, 51, 71 km' (geometric z = r0 H / (r0 - H)),
  // the 80 km start of the M/M0 table and the 86 km switch to Table I.
  const double r0 = us1976::kEarthRadius;
  std::vector<double> z;
  for (double H : {11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0}) {
    z.push_back(r0 * H / (r0 - H));
  }
  z.push_back(80000.0);
  for (double b : z) {
    SCOPED_TRACE(::testing::Message() << "boundary z = " << b << " m");
    const AirState lo = us1976_air(b - 1e-6);
    const AirState hi = us1976_air(b + 1e-6);
    EXPECT_NEAR(lo.temperature_K, hi.temperature_K, 1e-7);
    EXPECT_NEAR(lo.pressure_Pa / hi.pressure_Pa, 1.0, 1e-9);
    EXPECT_NEAR(lo.density_kg_m3 / hi.density_kg_m3, 1.0, 1e-9);
  }
  // 86 km: the layer equations and Table I meet to the table's digits (M to 4 digits).
  const AirState lo = us1976_air(86000.0 - 1e-6);
  const AirState hi = us1976_air(86000.0);
  EXPECT_NEAR(lo.temperature_K, hi.temperature_K, 1e-3);
  EXPECT_NEAR(lo.pressure_Pa / hi.pressure_Pa, 1.0, 1e-5);
  EXPECT_NEAR(lo.density_kg_m3 / hi.density_kg_m3, 1.0, 1e-4);
  // Above 86 km, across the rows of Table I: continuous.
  for (double b : {91e3, 100e3, 110e3, 120e3, 150e3, 500e3}) {
    EXPECT_NEAR(us1976_air(b - 1e-6).pressure_Pa / us1976_air(b + 1e-6).pressure_Pa, 1.0, 1e-8)
        << b;
  }
}

TEST(Us1976, LayerBasePressuresAreTheStandards) {
  // Table 4 of the standard: p_b at H = 11, 20, 32, 47, 51, 71 km'.
  const double r0 = us1976::kEarthRadius;
  const double H[] = {11000, 20000, 32000, 47000, 51000, 71000};
  const double p[] = {22632.06, 5474.889, 868.0187, 110.9063, 66.93887, 3.956420};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(us1976_air(r0 * H[i] / (r0 - H[i])).pressure_Pa / p[i], 1.0, 2e-6) << H[i];
  }
}

TEST(Us1976, MonotonicPressureAndDensity) {
  double p = INFINITY, rho = INFINITY;
  for (double z = -5000; z <= 1e6; z += 500) {
    const AirState a = us1976_air(z);
    ASSERT_LT(a.pressure_Pa, p) << z;
    ASSERT_LT(a.density_kg_m3, rho) << z;
    p = a.pressure_Pa;
    rho = a.density_kg_m3;
  }
}

TEST(Us1976, AboveTheTopIsAVacuumAtTheTopsTemperature) {
  // Above 1000 km geometric (here 1001.5 km and 1e9 m from a 1500 m site): no pressure, no
  // density; the temperature and speed of sound those of the top, so the Mach number stays
  // finite. At the top itself, the standard (Table I: 7.5138e-9 Pa).
  const UsStandardAtmosphere1976 site(1500.0);
  const AirState top = us1976_air(us1976::kMaxAltitude);
  EXPECT_EQ(site.at(site.top_m()).pressure_Pa, top.pressure_Pa);
  EXPECT_NEAR(top.pressure_Pa, 7.5138e-9, 1e-13);
  for (double h : {1e6, 1e9}) {
    const AirState a = site.at(h);
    EXPECT_EQ(a.pressure_Pa, 0.0) << h;
    EXPECT_EQ(a.density_kg_m3, 0.0) << h;
    EXPECT_EQ(a.temperature_K, top.temperature_K) << h;
    EXPECT_EQ(a.speed_of_sound_m_s, top.speed_of_sound_m_s) << h;
  }
  EXPECT_GE(site.max_altitude_m(), 1e300);  // the model has no top: flights go on up
}

TEST(Us1976, KinksAreTheLayersBasesAndTheTablesRows) {
  // Seen from a 1500 m site: the six layer bases below 86 km (geometric), the twelve rows of
  // Table 8 from 80 km, the rows of Table I from 86 km, ascending, shifted by the site. At each
  // layer base the temperature's slope jumps by the standard's lapse rates (one-sided slopes
  // at 1 m: at 11 km' from -6.5 K/km' to 0, in geometric metres times (r0 / (r0 + z))^2).
  const UsStandardAtmosphere1976 site(1500.0);
  const std::vector<double> k = site.kinks();
  ASSERT_TRUE(std::is_sorted(k.begin(), k.end()));
  const double r0 = us1976::kEarthRadius;
  const double tropopause = r0 * 11000.0 / (r0 - 11000.0);
  EXPECT_EQ(k.front(), tropopause - 1500.0);
  EXPECT_EQ(k.back(), us1976::kMaxAltitude - 1500.0);
  EXPECT_NE(std::find(k.begin(), k.end(), 80500.0 - 1500.0), k.end());
  EXPECT_NE(std::find(k.begin(), k.end(), 91000.0 - 1500.0), k.end());
  auto slope = [&](double z, double dz) {
    return (us1976_air(z + dz).temperature_K - us1976_air(z).temperature_K) / dz;
  };
  const double x = r0 / (r0 + tropopause);
  EXPECT_NEAR(slope(tropopause, -1.0), -0.0065 * x * x, 1e-8);
  EXPECT_NEAR(slope(tropopause, 1.0), 0.0, 1e-12);
}

TEST(Us1976, LaunchAltitudeShiftsAndRangeIsEnforced) {
  const UsStandardAtmosphere1976 site(1500.0);
  EXPECT_EQ(site.at(3500.0).pressure_Pa, us1976_air(5000.0).pressure_Pa);
  EXPECT_EQ(site.top_m(), 1e6 - 1500.0);
  EXPECT_THROW(site.at(-6501.0), PhysicsError);  // below -5 km geometric
  EXPECT_THROW(us1976_air(-5001.0), PhysicsError);
  EXPECT_THROW(us1976_air(1000001.0), PhysicsError);
  EXPECT_THROW(UsStandardAtmosphere1976(2e6), std::invalid_argument);
  EXPECT_THROW(UsStandardAtmosphere1976(-6000.0), std::invalid_argument);
}

}  // namespace
}  // namespace apogee

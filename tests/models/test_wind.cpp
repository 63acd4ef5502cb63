// The wind of the launch plane (models/wind.hpp): a constant, a table linear between its rows
// and held beyond them, and the table's rules.

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "apogee/models/wind.hpp"

namespace apogee {
namespace {

TEST(Wind, CalmAndConstant) {
  EXPECT_TRUE(Wind().calm());
  EXPECT_EQ(Wind().speed(1000.0), 0.0);
  EXPECT_TRUE(Wind(0.0).calm());
  const Wind w(-5.0);
  EXPECT_FALSE(w.calm());
  EXPECT_EQ(w.speed(-10.0), -5.0);
  EXPECT_EQ(w.speed(1e5), -5.0);
  EXPECT_NE(w.description().find("uprange"), std::string::npos);
}

TEST(Wind, ATableIsLinearBetweenItsRowsAndHeldBeyond) {
  const Wind w({0.0, 200.0, 1000.0}, {3.0, 5.0, 13.0});
  EXPECT_EQ(w.speed(-50.0), 3.0);
  EXPECT_EQ(w.speed(0.0), 3.0);
  EXPECT_DOUBLE_EQ(w.speed(100.0), 4.0);
  EXPECT_EQ(w.speed(200.0), 5.0);
  EXPECT_DOUBLE_EQ(w.speed(600.0), 9.0);
  EXPECT_EQ(w.speed(1000.0), 13.0);
  EXPECT_EQ(w.speed(5000.0), 13.0);
  EXPECT_TRUE(Wind({0.0, 10.0}, {0.0, 0.0}).calm());
}

TEST(Wind, ATableBreakingItsRulesIsRefusedNamingTheRow) {
  std::size_t row = 99;
  EXPECT_TRUE(wind_table_problem({0.0}, {1.0}, &row));
  EXPECT_TRUE(wind_table_problem({0.0, 1.0}, {1.0}, &row));
  ASSERT_TRUE(wind_table_problem({0.0, 100.0, 100.0}, {1.0, 2.0, 3.0}, &row));
  EXPECT_EQ(row, 2U);
  ASSERT_TRUE(wind_table_problem({0.0, 100.0}, {1.0, std::nan("")}, &row));
  EXPECT_EQ(row, 1U);
  EXPECT_FALSE(wind_table_problem({-10.0, 100.0}, {-1.0, 2.0}));
  EXPECT_THROW(Wind({0.0, 0.0}, {1.0, 2.0}), std::invalid_argument);
}

}  // namespace
}  // namespace apogee

// The optimal program in `apogee optimize`'s output (report.cpp): the `optimal` object, the
// fractions of the simple strategies and the CSV row (docs/theory/goddard.md, "In the CLI").
#include <gtest/gtest.h>

#include <string>

#include "apogee/core/error.hpp"
#include "apogee/io/report.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {
namespace {

TEST(OptimalReport, PaperCasesCarryTheOptimumAndFractions) {
  const Spec spec = Spec::paper_default();
  for (std::size_t i = 0; i < spec.case_count(); ++i) {
    const Case c = spec.at(i);
    EXPECT_FALSE(c.spec.max_thrust_N().has_value());
    const CaseResult r = solve_case(c.spec);
    const auto j = optimum_json(c, r);
    const double h_opt = j["optimal"]["apogee_m"].get<double>();
    EXPECT_EQ(j["optimal"]["structure"], "impulse_arc_coast");
    EXPECT_TRUE(j["optimal"]["max_thrust_N"].is_null());
    for (const char* s : {"constant_q", "constant_mdot"}) {
      const double f = j[s]["apogee_fraction_of_optimal"].get<double>();
      EXPECT_LT(f, 1.0) << s;
      EXPECT_GT(f, 0.7) << s;
      EXPECT_DOUBLE_EQ(f, j[s]["apogee_m"].get<double>() / h_opt);
    }
    const std::string rows = optimum_csv_rows(c, r);
    EXPECT_NE(rows.find(",optimal,ok,,,,semi_analytic,impulse_arc_coast,"), std::string::npos)
        << rows;
    std::size_t lines = 0;
    for (char ch : rows)
      lines += ch == '\n';
    EXPECT_EQ(lines, 3u);
  }
}

TEST(OptimalReport, ThrustBoundFromTheSpec) {
  const Spec spec = Spec::paper_default({"engine.max_thrust_to_weight=5", "vehicle.mass_ratio=6"});
  const Case c = spec.at(0);
  ASSERT_TRUE(c.spec.max_thrust_N().has_value());
  EXPECT_DOUBLE_EQ(*c.spec.max_thrust_N(), 5.0 * 1200.0 * 9.80665);
  const CaseResult r = solve_case(c.spec);
  EXPECT_EQ(r.optimal()->as<GoddardResult>()->structure, GoddardStructure::kFullThrustArc);
  EXPECT_NEAR(r.optimal()->trajectory.apogee_m, 57654.5,
              0.1);  // docs/theory/goddard.md, bounded table
  EXPECT_LT(r.constant_q()->trajectory.apogee_m, r.optimal()->trajectory.apogee_m);
  EXPECT_THROW(Spec::paper_default({"engine.max_thrust_to_weight=1"}), SpecError);
}

}  // namespace
}  // namespace apogee

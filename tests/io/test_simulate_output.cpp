// What `apogee simulate` prints (io/simulate_output.hpp): the extra columns a model's flight adds
// are described once (series_extra_fields, printed by `apogee fields simulate`), and every one
// described is written by some flight.

#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apogee/case/case_solver.hpp"
#include "apogee/io/simulate_output.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {
namespace {

CaseSpec case_of(const std::string& config, const std::vector<std::string>& sets) {
  return Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/" + config, sets).at(0).spec;
}

TEST(SimulateOutput, EveryExtraColumnOfEveryModelIsDescribedOnce) {
  std::set<std::string> described, common;
  for (const auto& f : series_fields())
    common.insert(f.csv);
  for (const auto& f : series_extra_fields()) {
    EXPECT_EQ(std::string(f.csv), std::string(f.json)) << "an extra is written under one name";
    EXPECT_TRUE(described.insert(f.csv).second) << f.csv << " is described twice";
    EXPECT_EQ(common.count(f.csv), 0U) << f.csv << " is a common column too";
  }
  struct Flight {
    CaseSpec spec;
    Strategy strategy;
  };
  const std::vector<std::string> plane = {"vehicle.dry_mass_kg=8", "vehicle.diameter_m=0.098",
                                          "launch.elevation_deg=85", "launch.rail_length_m=2"};
  const std::vector<Flight> flights = {
      {case_of("paper.json", {}), Strategy::kConstantQ},
      {case_of("paper.json", {}), Strategy::kConstantMdot},
      {case_of("paper.json", {}), Strategy::kOptimal},
      {case_of("us1976.json", {}), Strategy::kConstantQ},
      {case_of("motor_m1670.json", {}), Strategy::kThrustCurve},
      {case_of("motor_m1670.json", plane), Strategy::kThrustCurve},
  };
  std::set<std::string> written;
  for (const Flight& f : flights) {
    const Simulation sim = make_case_solver(f.spec)->simulate(f.strategy, std::nullopt, 5);
    for (const TimeSeries::Extra& e : sim.series.extras) {
      EXPECT_EQ(described.count(e.name), 1U) << e.name << " is not in series_extra_fields()";
      EXPECT_EQ(e.values.size(), sim.series.size()) << e.name;
      written.insert(e.name);
    }
  }
  EXPECT_EQ(written, described) << "a described column no flight writes";
}

}  // namespace
}  // namespace apogee

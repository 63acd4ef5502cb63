// The spec keys of the models beyond the paper's (docs/reference/models.md): accepted forms,
// defaults, sweeps, and bad parameters rejected with the JSON pointer.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/core/error.hpp"
#include "apogee/core/units.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/models/flight_model.hpp"
#include "apogee/models/us1976.hpp"

namespace apogee {
namespace {

using Json = nlohmann::ordered_json;
using Sets = std::vector<std::string>;

Json base() {
  return Json::parse(R"({
    "vehicle": { "dry_mass_kg": 200, "mass_ratio": 4, "diameter_m": 0.3, "drag_coefficient": 0.9 },
    "engine": { "chamber_temperature_K": 2500, "chamber_pressure_atm": 100 },
    "atmosphere": { "temperature_K": 300, "pressure_atm": 1 }
  })");
}

Json us1976_base() {
  Json j = base();
  j["atmosphere"] = {{"model", "us1976"}};
  j["gravity"] = {{"model", "inverse_square"}};
  return j;
}

void expect_rejected(const Json& j, const std::string& pointer, const std::string& fragment,
                     const Sets& sets = {}) {
  const std::string text = j.dump();
  SCOPED_TRACE("spec: " + text);
  try {
    const Spec s = Spec::from_text(text, "m.json", sets);
    ADD_FAILURE() << "accepted; expected an error at " << pointer;
  } catch (const SpecError& e) {
    EXPECT_EQ(e.pointer(), pointer) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << e.what() << "\nexpected: " << fragment;
  }
}

TEST(SpecModels, PaperSpecIsThePaperModelAndItsResolvedSpecIsUnchanged) {
  const Spec s = Spec::paper_default();
  EXPECT_TRUE(s.at(0).spec.is_paper_model());
  const Json& r = s.resolved();
  EXPECT_FALSE(r["atmosphere"].contains("model"));
  EXPECT_FALSE(r.contains("gravity"));
  EXPECT_FALSE(r["solver"].contains("rtol"));
  EXPECT_TRUE(r.contains("gravity_m_s2"));
}

TEST(SpecModels, Us1976AndInverseSquareDefaults) {
  const Spec s = Spec::from_text(us1976_base().dump(), "m.json");
  const CaseSpec c = s.at(0).spec;
  EXPECT_FALSE(c.is_paper_model());
  EXPECT_EQ(c.models.atmosphere, AtmosphereModel::kUs1976);
  EXPECT_EQ(c.models.gravity, GravityModel::kInverseSquare);
  EXPECT_EQ(c.models.launch_altitude_m, 0.0);
  EXPECT_EQ(c.models.planet_radius_m, 6371000.0);
  EXPECT_EQ(c.models.surface_gravity_m_s2, units::kStandardGravity);
  EXPECT_EQ(c.models.rtol, 1e-10);
  EXPECT_EQ(c.models.atol, 1e-8);
  EXPECT_NEAR(c.air_density_kg_m3, 1.2250, 1e-4);
  EXPECT_EQ(*c.air_pressure_Pa, 101325.0);
  const Json& r = s.resolved();
  EXPECT_EQ(r["atmosphere"]["model"], "us1976");
  EXPECT_EQ(r["gravity"]["model"], "inverse_square");
  EXPECT_EQ(r["gravity"]["radius_m"], 6371000.0);
  EXPECT_FALSE(r.contains("gravity_m_s2"));
}

TEST(SpecModels, LaunchAltitudeSetsTheLaunchAirAndGravity) {
  Json j = us1976_base();
  j["atmosphere"]["launch_altitude_m"] = 1500;
  const CaseSpec c = Spec::from_text(j.dump(), "m.json").at(0).spec;
  EXPECT_EQ(c.air_density_kg_m3, us1976_air(1500).density_kg_m3);
  const double x = 6371000.0 / (6371000.0 + 1500.0);
  EXPECT_DOUBLE_EQ(c.gravity_m_s2, units::kStandardGravity * x * x);
  EXPECT_LT(c.jet_velocity_m_s, 2000.0);
}

TEST(SpecModels, ConstantGravitySectionIsThePaperModel) {
  Json j = base();
  j["gravity"] = {{"model", "constant"}, {"surface_m_s2", 9.7}};
  const CaseSpec c = Spec::from_text(j.dump(), "m.json").at(0).spec;
  EXPECT_TRUE(c.is_paper_model());
  EXPECT_EQ(c.gravity_m_s2, 9.7);
}

TEST(SpecModels, ModelParametersSweepLikeOtherLeaves) {
  const Spec s =
      Spec::from_text(base().dump(), "m.json",
                      {"atmosphere.model=exponential", "atmosphere.scale_height_m=6000:8000:1000",
                       "engine.exit_pressure_atm=0.2,0.5"});
  EXPECT_EQ(s.case_count(), 6u);
  EXPECT_EQ(s.swept_paths(),
            (std::vector<std::string>{"engine.exit_pressure_atm", "atmosphere.scale_height_m"}));
  EXPECT_EQ(s.at(5).spec.models.scale_height_m, 8000.0);
  EXPECT_EQ(*s.at(5).spec.models.exit_pressure_Pa, 0.5 * units::kPascalPerAtmosphere);
}

TEST(SpecModels, CdTableAccepted) {
  Json j = base();
  j["vehicle"]["drag_coefficient"] = {{"mach", {0, 0.8, 1.2, 3}}, {"cd", {0.3, 0.35, 0.6, 0.4}}};
  const Spec s = Spec::from_text(j.dump(), "m.json");
  const CaseSpec c = s.at(0).spec;
  EXPECT_FALSE(c.is_paper_model());
  EXPECT_EQ(c.drag_coefficient, 0.3);
  EXPECT_EQ(c.models.cd_mach.size(), 4u);
  EXPECT_EQ(s.resolved()["vehicle"]["drag_coefficient"]["cd"][2], 0.6);
  EXPECT_DOUBLE_EQ(flight_model(c).drag->at(1.0), 0.475);
}

TEST(SpecModels, BadModelParametersAreRejectedWithThePointer) {
  Json j = base();
  j["atmosphere"]["model"] = "exponential";
  j["atmosphere"]["scale_height_m"] = -7200;
  expect_rejected(j, "/atmosphere/scale_height_m", "scale_height_m must be > 0");

  j = base();
  j["atmosphere"]["model"] = "us1967";
  expect_rejected(j, "/atmosphere/model", "did you mean \"us1976\"?");
  j["atmosphere"]["model"] = 3;
  expect_rejected(j, "/atmosphere/model", "expected a model name");

  j = us1976_base();
  j["atmosphere"]["launch_altitude_m"] = 1.2e6;
  expect_rejected(j, "/atmosphere/launch_altitude_m", "value 1200000: launch_altitude_m must be");
  j["atmosphere"]["launch_altitude_m"] = -6000;
  expect_rejected(j, "/atmosphere/launch_altitude_m", "-5000");

  j = us1976_base();
  j["atmosphere"]["temperature_K"] = 300;
  expect_rejected(j, "/atmosphere/temperature_K", "U.S. Standard Atmosphere 1976 defines");

  j = base();
  j["atmosphere"]["scale_height_m"] = 7200;
  expect_rejected(j, "/atmosphere/scale_height_m", "applies only to \"model\": \"exponential\"");
  j = base();
  j["atmosphere"]["launch_altitude_m"] = 100;
  expect_rejected(j, "/atmosphere/launch_altitude_m", "us1976");

  j = base();
  j["gravity"] = {{"model", "inverse-square"}};
  expect_rejected(j, "/gravity/model", "did you mean \"inverse_square\"?");
  j["gravity"] = {{"radius_m", 6e6}};
  expect_rejected(j, "/gravity/radius_m", "inverse_square");
  j["gravity"] = {{"model", "inverse_square"}, {"radius_m", -1}};
  expect_rejected(j, "/gravity/radius_m", "radius_m must be > 0");
  j["gravity"] = {{"model", "inverse_square"}};
  j["gravity_m_s2"] = 9.8;
  expect_rejected(j, "", "\"gravity_m_s2\" and the \"gravity\" section");

  j = base();
  j["engine"]["exit_pressure_atm"] = 150;
  expect_rejected(j, "/engine/exit_pressure_atm", "below the chamber pressure");
  j["engine"]["exit_pressure_Pa"] = 1000;
  j["engine"]["exit_pressure_atm"] = 0.1;
  expect_rejected(j, "/engine", "not both");
  j = Json::parse(R"({"vehicle": { "dry_mass_kg": 200, "mass_ratio": 4, "diameter_m": 0.3,
    "drag_coefficient": 0.9 }, "engine": { "jet_velocity_m_s": 1200, "exit_pressure_atm": 0.2 },
    "atmosphere": { "density_kg_m3": 1.2 }})");
  expect_rejected(j, "/engine/exit_pressure_atm", "chamber state");

  j = base();
  j["vehicle"]["drag_coefficient"] = {{"mach", {0, 1, 0.5}}, {"cd", {0.3, 0.4, 0.5}}};
  expect_rejected(j, "/vehicle/drag_coefficient/mach/2", "strictly increasing");
  j["vehicle"]["drag_coefficient"] = {{"mach", {0, 1, 2}}, {"cd", {0.3, 0.4}}};
  expect_rejected(j, "/vehicle/drag_coefficient", "equal lengths");
  j["vehicle"]["drag_coefficient"] = {{"mach", {0, 1}}, {"cd", {0.3, -0.4}}};
  expect_rejected(j, "/vehicle/drag_coefficient/cd/1", ">= 0");
  j["vehicle"]["drag_coefficient"] = {{"mach", {0}}, {"cd", {0.3}}};
  expect_rejected(j, "/vehicle/drag_coefficient", "at least 2 rows");
  j["vehicle"]["drag_coefficient"] = {{"mach", {0, "x"}}, {"cd", {0.3, 0.3}}};
  expect_rejected(j, "/vehicle/drag_coefficient/mach/1", "expected a number");
  j["vehicle"]["drag_coefficient"] = {{"mach", {0, 1}}, {"cdd", {0.3, 0.3}}};
  expect_rejected(j, "/vehicle/drag_coefficient/cdd", "did you mean \"cd\"?");

  j = base();
  j["solver"] = {{"rtol", 0.5}};
  expect_rejected(j, "/solver/rtol", "rtol must be in [1e-13, 1e-3]");
  j["solver"] = {{"atol_m", 0}};
  expect_rejected(j, "/solver/atol_m", "atol_m must be in");
}

TEST(SpecModels, SetOverridesOfModelsAreCheckedAndNamed) {
  try {
    Spec::from_text(base().dump(), "m.json", {"atmosphere.model=us1977"});
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.source(), "--set atmosphere.model=us1977");
    EXPECT_NE(std::string(e.what()).find("did you mean \"us1976\"?"), std::string::npos)
        << e.what();
  }
  const Spec s =
      Spec::from_text(us1976_base().dump(), "m.json", {"atmosphere.launch_altitude_m=0,1000,2000"});
  EXPECT_EQ(s.case_count(), 3u);
  EXPECT_GT(s.at(0).spec.air_density_kg_m3, s.at(2).spec.air_density_kg_m3);
}

TEST(SpecModels, ChamberMustExceedTheStandardsPressureAtLaunch) {
  Json j = us1976_base();
  j["engine"]["chamber_pressure_Pa"] = 150000;
  j["engine"].erase("chamber_pressure_atm");
  j["atmosphere"]["launch_altitude_m"] = -5000;  // p = 177.7 kPa
  expect_rejected(j, "/engine/chamber_pressure_Pa", "must exceed the ambient pressure");
}

TEST(SpecModels, LaunchValuesAreTheModelsAtLaunch) {
  // Spec::at takes the launch air, g and jet velocity from the models flight_model() flies.
  Json j = us1976_base();
  j["atmosphere"]["launch_altitude_m"] = 1500;
  j["engine"]["exit_pressure_atm"] = 0.5;
  j["vehicle"]["drag_coefficient"] = {{"mach", {0, 1, 2}}, {"cd", {0.5, 0.9, 0.6}}};
  const CaseSpec c = Spec::from_text(j.dump(), "m.json").at(0).spec;
  const FlightModel f = flight_model(c);
  const PaperModel launch = f.at_launch();
  const AirState air = f.atmosphere->at(0.0);
  EXPECT_EQ(c.air_density_kg_m3, air.density_kg_m3);
  EXPECT_EQ(*c.air_pressure_Pa, air.pressure_Pa);
  EXPECT_EQ(*c.air_temperature_K, air.temperature_K);
  EXPECT_EQ(c.gravity_m_s2, launch.g);
  EXPECT_EQ(c.jet_velocity_m_s, launch.v_j);
  EXPECT_EQ(c.drag_coefficient, f.drag->at(0.0));
  EXPECT_EQ(c.paper_model().K, launch.K);
}

}  // namespace
}  // namespace apogee

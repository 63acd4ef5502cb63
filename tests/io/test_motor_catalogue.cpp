// A catalogue of motors is a sweep (docs/reference/motors.md): engine.thrust_curve as a list of
// paths, in the spec or by --set a.eng,b.eng, swept after the numeric leaves; each case is the
// case of that motor alone (its curve, name, file and a .eng header's masses), its path the
// case's parameter; the list's rules (one format, not empty, each file's errors named by its
// pointer).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apogee/core/error.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {
namespace {

namespace fs = std::filesystem;

const std::string kMotors = std::string(APOGEE_SOURCE_DIR) + "/tests/data/motors/";

// A 4-inch rocket on `curve` (a JSON path or list of paths) in sea-level air.
std::string spec_text(const std::string& curve, const std::string& engine_extra = "",
                      const std::string& dry = "5") {
  return fmt::format(R"({{"vehicle": {{"dry_mass_kg": {}, "diameter_m": 0.102,
                          "drag_coefficient": 0.5}},
                          "engine": {{"thrust_curve": {} {}}},
                          "atmosphere": {{"density_kg_m3": 1.225}}}})",
                     dry, curve, engine_extra);
}

std::string quoted(const std::string& file) {
  return "\"" + kMotors + file + "\"";
}

const std::vector<std::string> kCatalogue = {"Cesaroni_J360.eng", "Cesaroni_M1300.eng",
                                             "Cesaroni_M1670.eng"};

void expect_same_case(const CaseSpec& a, const CaseSpec& b) {
  ASSERT_TRUE(a.motor && b.motor);
  EXPECT_EQ(a.motor->name, b.motor->name);
  EXPECT_EQ(a.motor->file, b.motor->file);
  EXPECT_EQ(a.motor->curve.times(), b.motor->curve.times());
  EXPECT_EQ(a.motor->curve.thrusts(), b.motor->curve.thrusts());
  EXPECT_EQ(a.motor->propellant_mass_kg, b.motor->propellant_mass_kg);
  EXPECT_EQ(a.motor->total_mass_kg, b.motor->total_mass_kg);
  EXPECT_EQ(a.launch_mass_kg, b.launch_mass_kg);
  EXPECT_EQ(a.dry_mass_kg, b.dry_mass_kg);
  EXPECT_EQ(a.jet_velocity_m_s, b.jet_velocity_m_s);
  EXPECT_EQ(a.models.motor_name, b.models.motor_name);
  EXPECT_EQ(a.models.motor_file, b.models.motor_file);
}

TEST(MotorCatalogue, EachCaseIsThatMotorAlone) {
  std::string list = "[";
  for (const auto& m : kCatalogue)
    list += (list.size() > 1 ? ", " : "") + quoted(m);
  list += "]";
  const Spec s = Spec::from_text(spec_text(list, "", "[5, 8]"), "catalogue");
  ASSERT_TRUE(s.sweeps_motors());
  EXPECT_EQ(s.case_count(), 6u);
  EXPECT_EQ(s.swept_paths(),
            (std::vector<std::string>{"vehicle.dry_mass_kg", "engine.thrust_curve"}));
  for (std::size_t i = 0; i < s.case_count(); ++i) {
    SCOPED_TRACE(i);
    const Case c = s.at(i);
    const std::string& motor = kCatalogue[i % 3];  // the motor varies fastest
    const std::string dry = i < 3 ? "5" : "8";
    ASSERT_EQ(c.parameters.size(), 1u);
    EXPECT_EQ(c.parameters[0].second, std::stod(dry));
    ASSERT_EQ(c.text_parameters.size(), 1u);
    EXPECT_EQ(c.text_parameters[0].first, "engine.thrust_curve");
    EXPECT_EQ(c.text_parameters[0].second, kMotors + motor);
    const Spec alone = Spec::from_text(spec_text(quoted(motor), "", dry), "alone");
    EXPECT_FALSE(alone.sweeps_motors());
    expect_same_case(c.spec, alone.at(0).spec);
  }
  // Each .eng header's masses, not the first motor's.
  EXPECT_EQ(s.at(0).spec.motor->propellant_mass_kg, 0.606);
  EXPECT_EQ(s.at(1).spec.motor->propellant_mass_kg, 3.595);
  EXPECT_EQ(s.at(2).spec.motor->total_mass_kg, 5.231);
  // The impulses of tests/data/motors/SOURCES.md (its own trapezoid sums, to 3 decimals).
  EXPECT_NEAR(s.at(1).spec.motor->curve.total_impulse_Ns(), 6420.953, 5e-4);
  // The resolved spec names the list as written.
  EXPECT_EQ(s.resolved()["engine"]["thrust_curve"].size(), 3u);
  EXPECT_FALSE(s.resolved()["engine"].contains("propellant_mass_kg"));
}

TEST(MotorCatalogue, SetGivesAListOfPathsAndOneMotorIsNoSweep) {
  const Spec set = Spec::from_text(
      spec_text(quoted("Cesaroni_M1670.eng")), "s.json",
      {fmt::format("engine.thrust_curve={0}Cesaroni_J360.eng,{0}Cesaroni_M1540.eng", kMotors)});
  EXPECT_EQ(set.case_count(), 2u);
  EXPECT_EQ(set.at(1).spec.motor->name, "M1540-IM");
  EXPECT_NEAR(set.at(1).spec.motor->curve.total_impulse_Ns(), 6819.000, 5e-4);  // ramp included
  EXPECT_EQ(set.at(1).text_parameters[0].second, kMotors + "Cesaroni_M1540.eng");
  const Spec one = Spec::from_text(spec_text("[" + quoted("Cesaroni_M1540.eng") + "]"), "s.json");
  EXPECT_FALSE(one.sweeps_motors());
  EXPECT_TRUE(one.swept_paths().empty());
  EXPECT_TRUE(one.at(0).text_parameters.empty());
  EXPECT_EQ(one.value("engine.propellant_mass_kg"), 3.778);  // one motor: its masses are leaves
}

TEST(MotorCatalogue, CsvMotorsShareTheSpecsMassesAndAListIsOneFormat) {
  const fs::path dir =
      fs::temp_directory_path() / ("apogee-catalogue-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "a.csv") << "time_s,thrust_N\n0,0\n0.5,500\n2,0\n";
  std::ofstream(dir / "b.csv") << "time_s,thrust_N\n0,0\n0.2,900\n1,0\n";
  const Spec s =
      Spec::from_text(spec_text(R"(["a.csv", "b.csv"])",
                                R"(, "propellant_mass_kg": [0.4, 0.5], "motor_mass_kg": 1)"),
                      (dir / "r.json").string());
  fs::remove_all(dir);
  ASSERT_EQ(s.case_count(), 4u);
  EXPECT_EQ(s.swept_paths(),
            (std::vector<std::string>{"engine.propellant_mass_kg", "engine.thrust_curve"}));
  for (std::size_t i = 0; i < 4; ++i) {
    const CaseSpec c = s.at(i).spec;
    EXPECT_EQ(c.motor->name, i % 2 == 0 ? "a.csv" : "b.csv");
    EXPECT_EQ(c.motor->file, (dir / (i % 2 == 0 ? "a.csv" : "b.csv")).string());
    EXPECT_EQ(c.motor->propellant_mass_kg, i < 2 ? 0.4 : 0.5);
    EXPECT_EQ(c.motor->total_mass_kg, 1.0);
  }
  // .eng and CSV motors do not mix: the masses come from the headers or from the spec.
  try {
    Spec::from_text(spec_text("[" + quoted("Cesaroni_J360.eng") + ", \"x.csv\"]",
                              R"(, "propellant_mass_kg": 1, "motor_mass_kg": 2)"),
                    "s.json");
    ADD_FAILURE() << "a mixed list accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.pointer(), "/engine/thrust_curve/1");
    EXPECT_NE(std::string(e.what()).find("all .eng files or all .csv files"), std::string::npos)
        << e.what();
  }
}

// The message of the spec `text`, which must be refused, and its pointer.
std::pair<std::string, std::string> refusal(const std::string& text,
                                            const std::vector<std::string>& sets = {}) {
  try {
    Spec::from_text(text, "s.json", sets);
  } catch (const SpecError& e) {
    return {e.pointer(), e.what()};
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

TEST(MotorCatalogue, TheListsRulesNameTheElement) {
  auto [p1, m1] = refusal(spec_text("[]"));
  EXPECT_EQ(p1, "/engine/thrust_curve");
  EXPECT_NE(m1.find("a list of motors must not be empty"), std::string::npos) << m1;
  auto [p2, m2] = refusal(spec_text("[" + quoted("Cesaroni_J360.eng") + ", 3]"));
  EXPECT_EQ(p2, "/engine/thrust_curve/1");
  EXPECT_NE(m2.find("expected the path of a motor file"), std::string::npos) << m2;
  auto [p3, m3] = refusal(spec_text("[" + quoted("Cesaroni_J360.eng") + ", \"no_such.eng\"]"));
  EXPECT_EQ(p3, "/engine/thrust_curve/1");
  EXPECT_NE(m3.find("the motor file no_such.eng: no such file"), std::string::npos) << m3;
  auto [p4, m4] = refusal(spec_text(quoted("Cesaroni_J360.eng")),
                          {"engine.thrust_curve=" + kMotors + "Cesaroni_J360.eng,motor.txt"});
  EXPECT_EQ(p4, "/engine/thrust_curve/1");
  EXPECT_NE(m4.find("a motor file is a RASP .eng file or a .csv"), std::string::npos) << m4;
  // A catalogue is a sweep: one-case questions (dispersion, size) ask for one motor.
  const Spec s = Spec::from_text(
      spec_text("[" + quoted("Cesaroni_J360.eng") + ", " + quoted("Cesaroni_M1670.eng") + "]"),
      "s.json");
  try {
    s.sample({}, "size");
    ADD_FAILURE() << "a catalogue sampled";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("the spec sweeps engine.thrust_curve"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace apogee

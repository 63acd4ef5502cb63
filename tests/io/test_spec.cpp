// Input validation of the rocket spec (src/io/spec.cpp): every rule rejects its bad spec with the
// right JSON pointer and a message that says why; the accepted forms mean what
// docs/reference/spec.md says.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <unistd.h>

#include "apogee/core/error.hpp"
#include "apogee/io/input_file.hpp"
#include "apogee/io/spec.hpp"

namespace apogee {
namespace {

using Json = nlohmann::ordered_json;
using Sets = std::vector<std::string>;

constexpr const char* kSource = "test.json";

// A valid one-case spec: the paper's vehicle with mass ratio 4.
Json base() {
  return Json::parse(R"({
    "description": "one case of the paper",
    "vehicle": { "dry_mass_kg": 200, "mass_ratio": 4, "diameter_m": 0.3, "drag_coefficient": 0.9 },
    "engine": { "chamber_temperature_K": 2500, "chamber_pressure_atm": 100,
                "gamma": 1.4, "gas_constant_J_kgK": 287.05 },
    "atmosphere": { "temperature_K": 300, "pressure_atm": 1, "gas_constant_J_kgK": 287.05 },
    "gravity_m_s2": 9.80665,
    "solver": { "intervals": 100 }
  })");
}

// A valid spec whose jet velocity is given directly and whose air density is given.
Json direct_base() {
  return Json::parse(R"({
    "vehicle": { "dry_mass_kg": 200, "mass_ratio": 4, "diameter_m": 0.3, "drag_coefficient": 0.9 },
    "engine": { "jet_velocity_m_s": 1200 },
    "atmosphere": { "density_kg_m3": 1.17 }
  })");
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs from_text and checks that it throws a SpecError with `pointer` and a message holding
// `fragment` (and, when given, the source `source`).
void expect_rejected(const std::string& text, const std::string& pointer,
                     const std::string& fragment, const Sets& sets = {},
                     const std::string& source = kSource) {
  SCOPED_TRACE("spec: " + text.substr(0, 300));
  try {
    const Spec spec = Spec::from_text(text, kSource, sets);
    ADD_FAILURE() << "accepted (" << spec.case_count() << " cases); expected a SpecError at \""
                  << pointer << "\" saying \"" << fragment << "\"";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.pointer(), pointer) << "message: " << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message: " << e.what() << "\nexpected fragment: " << fragment;
    EXPECT_EQ(e.source(), source) << "message: " << e.what();
    // The documented shape: SOURCE: /pointer: [value V: ]rule.
    const std::string head =
        pointer.empty() ? e.source() + ": " : e.source() + ": " + pointer + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(head, 0), 0u) << "message: " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a " << typeid(e).name() << " instead of a SpecError: " << e.what();
  }
}

void expect_doc_rejected(const Json& doc, const std::string& pointer, const std::string& fragment) {
  expect_rejected(doc.dump(), pointer, fragment);
}

Spec accepted(const Json& doc, const Sets& sets = {}) {
  return Spec::from_text(doc.dump(), kSource, sets);
}

// ---- one table row per rule ---------------------------------------------------------------------
// A case that tests/bad_specs/ holds as a file (the same leaf, rule and kind of value) is kept
// there only: tests/cli/test_bad_specs.sh asserts exit 2, the file named and the pointer and the
// rule at the head of the message. The table holds the rest: other leaves and values of a rule.

struct BadSpec {
  const char* name;
  std::function<void(Json&)> mutate;
  const char* pointer;
  const char* fragment;
  std::function<Json()> start = base;
};

void PrintTo(const BadSpec& b, std::ostream* os) {
  *os << b.name;
}

class BadSpecRule : public ::testing::TestWithParam<BadSpec> {};

TEST_P(BadSpecRule, IsRejectedWithPointerAndReason) {
  const BadSpec& b = GetParam();
  Json doc = b.start();
  b.mutate(doc);
  expect_doc_rejected(doc, b.pointer, b.fragment);
}

const BadSpec kBadSpecs[] = {
    // Masses and the mass ratio.
    {"DryMassNegativeZero", [](Json& j) { j["vehicle"]["dry_mass_kg"] = -0.0; },
     "/vehicle/dry_mass_kg", "must be > 0"},
    {"MassRatioBelowOne", [](Json& j) { j["vehicle"]["mass_ratio"] = 0.5; }, "/vehicle/mass_ratio",
     "must be > 1"},
    {"MassRatioRangeStartsAtOne",
     [](Json& j) {
       j["vehicle"]["mass_ratio"] = {{"from", 1}, {"to", 3}, {"step", 1}};
     },
     "/vehicle/mass_ratio", "must be > 1"},
    {"PropellantMassNegative",
     [](Json& j) {
       j["vehicle"].erase("mass_ratio");
       j["vehicle"]["propellant_mass_kg"] = -5;
     },
     "/vehicle/propellant_mass_kg", "must be > 0"},
    // Both members of an alternative pair.
    {"JetVelocityAndChamberPressure",
     [](Json& j) {
       j["engine"] = {{"jet_velocity_m_s", 1200}, {"chamber_pressure_Pa", 1e7}};
     },
     "/engine/chamber_pressure_Pa", "remove \"jet_velocity_m_s\""},
    {"JetVelocityAndGamma", [](Json& j) { j["engine"]["gamma"] = 1.3; }, "/engine/gamma",
     "applies only to a jet velocity computed from the chamber", direct_base},
    {"JetVelocityAndGasConstant", [](Json& j) { j["engine"]["gas_constant_J_kgK"] = 300; },
     "/engine/gas_constant_J_kgK", "applies only", direct_base},
    {"DensityAndAirGasConstant", [](Json& j) { j["atmosphere"]["gas_constant_J_kgK"] = 287; },
     "/atmosphere/gas_constant_J_kgK", "applies only to a density computed", direct_base},
    // Engine and atmosphere.
    {"GammaBelowOne", [](Json& j) { j["engine"]["gamma"] = 0.9; }, "/engine/gamma", "must be > 1"},
    {"EngineGasConstantZero", [](Json& j) { j["engine"]["gas_constant_J_kgK"] = 0; },
     "/engine/gas_constant_J_kgK", "must be > 0"},
    {"AirGasConstantNegative", [](Json& j) { j["atmosphere"]["gas_constant_J_kgK"] = -1; },
     "/atmosphere/gas_constant_J_kgK", "must be > 0"},
    {"AmbientPressurePaNegative",
     [](Json& j) {
       j["atmosphere"].erase("pressure_atm");
       j["atmosphere"]["pressure_Pa"] = -101325;
     },
     "/atmosphere/pressure_Pa", "must be > 0"},
    {"JetVelocityZero", [](Json& j) { j["engine"]["jet_velocity_m_s"] = 0; },
     "/engine/jet_velocity_m_s", "must be > 0", direct_base},
    {"ChamberPressureEqualsAmbient", [](Json& j) { j["engine"]["chamber_pressure_atm"] = 1; },
     "/engine/chamber_pressure_atm", "must exceed the ambient pressure"},
    {"ChamberPressurePaBelowAmbientPa",
     [](Json& j) {
       j["engine"].erase("chamber_pressure_atm");
       j["engine"]["chamber_pressure_Pa"] = 50000;
       j["atmosphere"].erase("pressure_atm");
       j["atmosphere"]["pressure_Pa"] = 101325;
     },
     "/engine/chamber_pressure_Pa", "must exceed the ambient pressure"},
    {"ChamberPressureBelowAmbientDensityGiven",
     [](Json& j) {
       j["atmosphere"] = {{"density_kg_m3", 1.2}, {"pressure_atm", 200}};
     },
     "/engine/chamber_pressure_atm", "must exceed the ambient pressure"},
    // Vehicle shape.
    {"DiameterNegative", [](Json& j) { j["vehicle"]["diameter_m"] = -0.3; }, "/vehicle/diameter_m",
     "must be > 0"},
    {"GravityZero", [](Json& j) { j["gravity_m_s2"] = 0; }, "/gravity_m_s2",
     "gravity_m_s2 must be > 0"},
    // Solver settings.
    {"IntervalsZero", [](Json& j) { j["solver"]["intervals"] = 0; }, "/solver/intervals",
     "whole number"},
    {"IntervalsHuge", [](Json& j) { j["solver"]["intervals"] = 1e9; }, "/solver/intervals",
     "from 2 to 100000000"},
    {"IntervalsRangeWithFraction",
     [](Json& j) {
       j["solver"]["intervals"] = {{"from", 2}, {"to", 3}, {"step", 0.5}};
     },
     "/solver/intervals", "whole number"},
    {"PhiRZero", [](Json& j) { j["solver"]["phi_r"] = 0; }, "/solver/phi_r", "must be in (0, 1]"},
    {"CaNegative", [](Json& j) { j["solver"]["c_a"] = -0.25; }, "/solver/c_a", "c_a must be >= 0"},
    {"XtolTooSmall", [](Json& j) { j["solver"]["xtol_rel"] = 1e-20; }, "/solver/xtol_rel",
     "must be in [1e-15, 1e-2]"},
    // Unknown keys, with the closest valid name.
    {"UnitSuffixForgotten", [](Json& j) { j["vehicle"]["dry_mass"] = 200; }, "/vehicle/dry_mass",
     "did you mean \"dry_mass_kg\"?"},
    {"WrongUnitSuffix", [](Json& j) { j["engine"]["chamber_pressure_bar"] = 100; },
     "/engine/chamber_pressure_bar", "did you mean \"chamber_pressure_Pa\"?"},
    {"SectionInWrongCase", [](Json& j) { j["Engine"] = Json::object(); }, "/Engine",
     "did you mean \"engine\"?"},
    {"MisspeltTopLevelLeaf", [](Json& j) { j["gravity"] = 9.8; }, "/gravity",
     "did you mean \"gravity_m_s2\"?"},
    {"UnknownKeyFarFromAll", [](Json& j) { j["vehicle"]["zzz"] = 1; }, "/vehicle/zzz",
     "unknown key (valid keys of vehicle: dry_mass_kg, mass_ratio"},
    {"UnknownTopLevelKeyFarFromAll", [](Json& j) { j["qqqqqqqq"] = 1; }, "/qqqqqqqq",
     "valid keys: "},
    {"LeafInWrongSection", [](Json& j) { j["vehicle"]["gamma"] = 1.4; }, "/vehicle/gamma",
     "unknown key"},
    // Wrong types.
    {"NestedList", [](Json& j) { j["vehicle"]["mass_ratio"] = Json::array({Json::array({4})}); },
     "/vehicle/mass_ratio/0", "expected a number, got a list"},
    {"StringForTopLevelNumber", [](Json& j) { j["gravity_m_s2"] = "9.8"; }, "/gravity_m_s2",
     "expected a number, got a string"},
    {"SectionIsNumber", [](Json& j) { j["solver"] = 100; }, "/solver",
     "a section must be an object, got a number"},
    // Missing keys and sections.
    {"MissingVehicle", [](Json& j) { j.erase("vehicle"); }, "",
     "missing required section \"vehicle\""},
    {"MissingAtmosphere", [](Json& j) { j.erase("atmosphere"); }, "",
     "missing required section \"atmosphere\""},
    {"MissingDiameter", [](Json& j) { j["vehicle"].erase("diameter_m"); }, "/vehicle",
     "missing required key \"diameter_m\""},
    {"MissingDragCoefficient", [](Json& j) { j["vehicle"].erase("drag_coefficient"); }, "/vehicle",
     "missing required key \"drag_coefficient\""},
    {"MissingChamberTemperature", [](Json& j) { j["engine"].erase("chamber_temperature_K"); },
     "/engine", "give \"jet_velocity_m_s\", \"isp_s\", a \"thrust_curve\" or the chamber state"},
    {"MissingChamberPressure", [](Json& j) { j["engine"].erase("chamber_pressure_atm"); },
     "/engine", "give \"chamber_pressure_atm\" or \"chamber_pressure_Pa\""},
    {"EmptyEngine", [](Json& j) { j["engine"] = Json::object(); }, "/engine",
     "missing required key"},
    {"MissingAirTemperatureAndDensity", [](Json& j) { j["atmosphere"].erase("temperature_K"); },
     "/atmosphere", "give \"density_kg_m3\" or \"temperature_K\""},
    {"DensityWithoutPressureForChamber",
     [](Json& j) {
       j["atmosphere"] = {{"density_kg_m3", 1.2}};
     },
     "/atmosphere", "the ideal expansion of the jet needs the ambient pressure"},
    // Lists and ranges.
    {"RangeTooLong",
     [](Json& j) {
       j["vehicle"]["mass_ratio"] = {{"from", 2}, {"to", 1e6}, {"step", 1e-3}};
     },
     "/vehicle/mass_ratio", "a leaf may have at most 10000000"},
    {"RangeInfinitelyLong",
     [](Json& j) {
       j["vehicle"]["drag_coefficient"] = {{"from", -1e308}, {"to", 1e308}, {"step", 1e-300}};
     },
     "/vehicle/drag_coefficient", "a leaf may have at most"},
    {"RangeUnknownKeyFar",
     [](Json& j) {
       j["vehicle"]["mass_ratio"] = {{"from", 2}, {"to", 10}, {"count", 5}};
     },
     "/vehicle/mass_ratio/count", "unknown key in a range"},
    {"RangeStringBound",
     [](Json& j) {
       j["vehicle"]["mass_ratio"] = {{"from", "2"}, {"to", 10}, {"step", 1}};
     },
     "/vehicle/mass_ratio/from", "expected a number, got a string"},
};

INSTANTIATE_TEST_SUITE_P(Validation, BadSpecRule, ::testing::ValuesIn(kBadSpecs),
                         [](const ::testing::TestParamInfo<BadSpec>& spec) {
                           return std::string(spec.param.name);
                         });

// ---- limits on what is allowed ------------------------------------------------------------------

TEST(SpecRules, DragCoefficientZeroIsAllowed) {
  Json j = base();
  j["vehicle"]["drag_coefficient"] = 0;
  const Spec s = accepted(j);
  EXPECT_EQ(s.at(0).spec.drag_coefficient, 0.0);
  EXPECT_EQ(s.at(0).spec.drag_constant_kg_m(), 0.0);
}

TEST(SpecRules, SmallestAllowedSolverSettings) {
  Json j = base();
  j["solver"] = {{"intervals", 2}, {"phi_r", 1}, {"c_a", 0}};
  const Spec s = accepted(j);
  EXPECT_EQ(s.at(0).spec.solver.intervals, 2);
}

TEST(SpecRules, SolverAndGravityAreOptional) {
  Json j = base();
  j.erase("solver");
  j.erase("gravity_m_s2");
  j.erase("description");
  const Spec s = accepted(j);
  EXPECT_EQ(s.at(0).spec.solver.intervals, 100);
  EXPECT_DOUBLE_EQ(s.at(0).spec.gravity_m_s2, 9.80665);
}

TEST(SpecRules, GammaAndGasConstantsDefault) {
  Json j = base();
  j["engine"].erase("gamma");
  j["engine"].erase("gas_constant_J_kgK");
  j["atmosphere"].erase("gas_constant_J_kgK");
  const Spec a = accepted(j);
  const Spec b = accepted(base());
  ASSERT_TRUE(a.at(0).spec.chamber.has_value());
  EXPECT_DOUBLE_EQ(a.at(0).spec.chamber->gamma, 1.4);
  EXPECT_NEAR(a.at(0).spec.jet_velocity_m_s, b.at(0).spec.jet_velocity_m_s,
              1e-3 * b.at(0).spec.jet_velocity_m_s);
}

TEST(SpecRules, DirectJetVelocityAndDensity) {
  const Spec s = accepted(direct_base());
  const CaseSpec c = s.at(0).spec;
  EXPECT_FALSE(c.chamber.has_value());
  EXPECT_EQ(c.jet_velocity_m_s, 1200.0);
  EXPECT_EQ(c.air_density_kg_m3, 1.17);
  EXPECT_EQ(c.launch_mass_kg, 800.0);
}

// ---- finite numbers only ------------------------------------------------------------------------

TEST(SpecFinite, NanAndInfinityLiteralsAreInvalidJson) {
  for (const char* literal : {"NaN", "nan", "Infinity", "-Infinity", "inf"}) {
    std::string text = base().dump();
    const std::string from = "\"dry_mass_kg\":200";
    text.replace(text.find(from), from.size(), std::string("\"dry_mass_kg\":") + literal);
    expect_rejected(text, "", "invalid JSON");
    expect_rejected(text, "", "line 1, column");
  }
}

// 1e999 is valid JSON syntax whose value overflows a double.
TEST(SpecFinite, HugeLiteralIsRejectedAsASpecError) {
  std::string text = base().dump();
  const std::string from = "\"dry_mass_kg\":200";
  text.replace(text.find(from), from.size(), "\"dry_mass_kg\":1e999");
  try {
    Spec::from_text(text, kSource);
    ADD_FAILURE() << "1e999 accepted";
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("1e999"), std::string::npos) << e.what();
    EXPECT_EQ(e.source(), kSource);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "1e999 threw a non-SpecError (the CLI maps it to exit 3, not 2): " << e.what();
  }
}

TEST(SpecFinite, InfiniteSetValuesAreRejected) {
  expect_rejected(base().dump(), "/vehicle/mass_ratio/0", "must be a finite number",
                  {"vehicle.mass_ratio=inf,4"}, "--set vehicle.mass_ratio=inf,4");
  expect_rejected(base().dump(), "/vehicle/mass_ratio/step", "must be a finite number",
                  {"vehicle.mass_ratio=2:10:inf"}, "--set vehicle.mass_ratio=2:10:inf");
}

// A NaN given through --set must be named as such, not printed as "null".
TEST(SpecFinite, NanSetValueIsNamedInTheMessage) {
  try {
    Spec::from_text(base().dump(), kSource, {"vehicle.mass_ratio=nan,4"});
    ADD_FAILURE() << "nan accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.pointer(), "/vehicle/mass_ratio/0");
    EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
    // The source "--set ...=nan,4" holds "nan" already: the value itself must name it.
    EXPECT_NE(e.value().find("nan"), std::string::npos)
        << "the value is shown as: " << e.value() << "\n"
        << e.what();
  }
}

TEST(SpecFinite, HugeSetValueIsRejectedAsASpecError) {
  try {
    Spec::from_text(base().dump(), kSource, {"vehicle.mass_ratio=1e999"});
    ADD_FAILURE() << "1e999 accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.source(), "--set vehicle.mass_ratio=1e999");
    EXPECT_EQ(e.pointer(), "/vehicle/mass_ratio");
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-SpecError (exit 3 instead of 2): " << e.what();
  }
}

// ---- the JSON text itself -----------------------------------------------------------------------

TEST(SpecJson, MalformedJsonNamesLineAndColumn) {
  const std::string text = "{\n  \"vehicle\": { \"dry_mass_kg\": 200, },\n}\n";
  try {
    Spec::from_text(text, kSource);
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("test.json: invalid JSON", 0), 0u) << what;
    EXPECT_NE(what.find("line 2"), std::string::npos) << what;
    EXPECT_NE(what.find("column"), std::string::npos) << what;
  }
}

TEST(SpecJson, TruncatedAndGarbageText) {
  expect_rejected(base().dump().substr(0, 40), "", "line 1, column");
  expect_rejected("{\"vehicle\": {} } trailing", "", "invalid JSON");
  expect_rejected("{'vehicle': {}}", "", "invalid JSON");
  expect_rejected("{\"vehicle\": {\"dry_mass_kg\": 200 // comment\n}}", "", "line");
}

TEST(SpecJson, NotUtf8) {
  expect_rejected("{\"description\": \"\xff\xfe\"}", "", "invalid JSON");
  expect_rejected("{\"description\": \"\xc3\"}", "", "line 1, column");
}

TEST(SpecJson, Utf8ByteOrderMarkIsAccepted) {
  const std::string text = "\xef\xbb\xbf" + base().dump();
  EXPECT_EQ(Spec::from_text(text, kSource).case_count(), 1u);
}

TEST(SpecJson, EmptyAndWhitespaceOnly) {
  expect_rejected("", "", "the spec is empty");
  expect_rejected(" \n\t\r\n ", "", "the spec is empty");
}

TEST(SpecJson, NotAnObject) {
  expect_rejected("[1, 2, 3]", "", "a spec is a JSON object, got a list");
  expect_rejected("\"paper\"", "", "a spec is a JSON object, got a string");
  expect_rejected("42", "", "a spec is a JSON object, got a number");
  expect_rejected("null", "", "a spec is a JSON object, got null");
}

TEST(SpecJson, DuplicateKeysAreRejected) {
  expect_rejected(R"({"vehicle": {}, "vehicle": {}})", "/vehicle", "duplicate key");
  std::string text = base().dump();
  const std::string from = "\"dry_mass_kg\":200";
  text.replace(text.find(from), from.size(), "\"dry_mass_kg\":200,\"dry_mass_kg\":300");
  expect_rejected(text, "/vehicle/dry_mass_kg", "duplicate key");
  expect_rejected(R"({"vehicle": {"mass_ratio": {"from": 2, "from": 3}}})",
                  "/vehicle/mass_ratio/from", "duplicate key");
  expect_rejected(R"({"vehicle": {"mass_ratio": [2, {"a": 1, "a": 2}]}})",
                  "/vehicle/mass_ratio/1/a", "duplicate key");
}

TEST(SpecJson, SameKeyInDifferentObjectsIsNotADuplicate) {
  // gas_constant_J_kgK is in both engine and atmosphere.
  EXPECT_NO_THROW(accepted(base()));
  EXPECT_NO_THROW(
      parse_json_strict(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})", kSource));
}

std::string nested(int arrays) {
  return "{\"vehicle\":" + std::string(static_cast<std::size_t>(arrays), '[') +
         std::string(static_cast<std::size_t>(arrays), ']') + "}";
}

TEST(SpecJson, NestingDeeperThan16IsRejected) {
  EXPECT_NO_THROW(parse_json_strict(nested(15), kSource));  // 16 levels, the root included
  for (int n : {17, 18, 40, 100000}) {
    SCOPED_TRACE(n);
    try {
      parse_json_strict(nested(n), kSource);
      ADD_FAILURE() << "accepted";
    } catch (const SpecError& e) {
      EXPECT_NE(std::string(e.what()).find("nesting deeper than 16"), std::string::npos)
          << e.what();
    }
  }
  expect_rejected(nested(40), "", "nesting deeper than 16");
  // A deep but unterminated document fails at the depth limit, not by exhausting the stack.
  expect_rejected(std::string(1000000, '['), "", "nesting deeper than 16");
}

// RFC 6901: a key holding '/' or '~' is escaped in a JSON pointer.
TEST(SpecJson, PointerEscapesSlashAndTilde) {
  expect_rejected(R"({"a/b": 1})", "/a~1b", "unknown key");
  Json j = base();
  j["vehicle"]["m~x"] = 1;
  expect_doc_rejected(j, "/vehicle/m~0x", "unknown key");
}

// ---- sources: files, directories ---------------------------------------------------------------

TEST(SpecFile, MissingFileAndDirectory) {
  const std::string missing = "/nonexistent-apogee-dir/spec.json";
  try {
    Spec::from_file(missing);
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.source(), missing);
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  const std::string dir = std::filesystem::temp_directory_path().string();
  try {
    Spec::from_file(dir);
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.source(), dir);
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

// The message of the SpecError Spec::from_file(path) throws (fails the test if none).
std::string file_error(const std::string& path) {
  try {
    Spec::from_file(path);
    ADD_FAILURE() << "accepted " << path;
  } catch (const SpecError& e) {
    EXPECT_EQ(e.source(), quoted_text(path));
    return e.what();
  }
  return "";
}

TEST(SpecFile, EachReasonAFileCannotBeReadIsReported) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("apogee-test-read-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string loop = (dir / "loop-a.json").string();
  fs::create_symlink(dir / "loop-b.json", loop);
  fs::create_symlink(loop, dir / "loop-b.json");
  EXPECT_EQ(file_error(loop), loop + ": cannot be read: too many levels of symbolic links");
  const std::string long_name = (dir / std::string(300, 'x')).string();
  EXPECT_NE(file_error(long_name).find(": cannot be read: file name too long"), std::string::npos);
  EXPECT_EQ(file_error("/dev/zero"),
            "/dev/zero: larger than 16 MiB (16777216 bytes), the limit for a spec file");
  if (::access("/proc/self/mem", R_OK) == 0) {
    EXPECT_EQ(file_error("/proc/self/mem"), "/proc/self/mem: cannot be read: input/output error");
  }
  fs::remove_all(dir);
}

TEST(SpecFile, LongNamesAreCutInMessages) {
  const std::string path = "/nonexistent-apogee-dir/" + std::string(5000, 'y') + ".json";
  const std::string what = file_error(path);
  EXPECT_EQ(what, quoted_text(path) + ": cannot be read: file name too long");
  EXPECT_EQ(quoted_text(path).size(), kMaxQuotedChars);
  EXPECT_TRUE(quoted_text(path).ends_with("yyy..."));
  EXPECT_EQ(quoted_text("short"), "short");
  // A cut never splits a UTF-8 character.
  std::string accents;
  for (int i = 0; i < 150; ++i) {
    accents += "\xC3\xA9";  // e acute
  }
  const std::string cut = quoted_text(accents);
  EXPECT_LE(cut.size(), kMaxQuotedChars);
  EXPECT_EQ((cut.size() - 3) % 2, 0u);
}

TEST(SpecJson, NulByteAnywhereIsRefusedWithItsOffset) {
  // nlohmann's lexer stops at a NUL: a spec followed by a NUL and garbage, or by a second spec,
  // was read as the first spec alone.
  const std::string spec = base().dump();
  Json bad = base();
  bad["vehicle"]["mass_ratio"] = 0.5;
  for (const std::string& text :
       {spec + std::string(1, '\0') + "garbage", spec + std::string(1, '\0') + bad.dump(),
        std::string(1, '\0') + spec, spec.substr(0, 20) + std::string(1, '\0') + spec.substr(20)}) {
    expect_rejected(
        text, "",
        fmt::format("a NUL byte at byte offset {}: a spec is JSON text", text.find('\0')));
  }
}

TEST(SpecOverride, UnsetRemovesAKeyBeforeTheSets) {
  Json j = base();
  j["vehicle"].erase("mass_ratio");
  j["vehicle"]["propellant_mass_kg"] = 600;
  const Spec spec =
      Spec::from_text(j.dump(), kSource, {"vehicle.mass_ratio=4"}, {"vehicle.propellant_mass_kg"});
  EXPECT_DOUBLE_EQ(spec.at(0).spec.launch_mass_kg, 800.0);
  EXPECT_FALSE(spec.resolved()["vehicle"].contains("propellant_mass_kg"));
  // --set PATH=null is the same removal, in the order of the sets.
  const Spec by_null = Spec::from_text(j.dump(), kSource,
                                       {"vehicle.propellant_mass_kg=null", "vehicle.mass_ratio=4"});
  EXPECT_DOUBLE_EQ(by_null.at(0).spec.launch_mass_kg, 800.0);
  // A defaulted leaf, a section and the description can be removed too.
  EXPECT_DOUBLE_EQ(
      Spec::from_text(base().dump(), kSource, {}, {"engine.gamma"}).at(0).spec.chamber->gamma, 1.4);
  Json g = base();
  g.erase("gravity_m_s2");
  g["gravity"] = {{"model", "inverse_square"}};
  EXPECT_EQ(Spec::from_text(g.dump(), kSource, {"gravity_m_s2=9.8"}, {"gravity"})
                .at(0)
                .spec.models.gravity,
            GravityModel::kConstant);
  EXPECT_EQ(Spec::from_text(base().dump(), kSource, {}, {"description"}).case_count(), 1u);
}

TEST(SpecOverride, UnsetOfAKeyNotThereIsAnErrorNamingIt) {
  const std::string text = base().dump();
  auto expect_unset_rejected = [&](const Sets& sets, const Sets& unsets, const std::string& where,
                                   const std::string& pointer, const std::string& fragment) {
    try {
      Spec::from_text(text, kSource, sets, unsets);
      ADD_FAILURE() << "accepted";
    } catch (const SpecError& e) {
      EXPECT_EQ(e.source(), where);
      EXPECT_EQ(e.pointer(), pointer);
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_unset_rejected({}, {"vehicle.propellant_mass_kg"}, "--unset vehicle.propellant_mass_kg",
                        "/vehicle/propellant_mass_kg",
                        "the spec has no such key, nothing to remove (it has vehicle.dry_mass_kg, "
                        "vehicle.mass_ratio, vehicle.diameter_m, vehicle.drag_coefficient)");
  expect_unset_rejected({}, {"vehicle.mass_ration"}, "--unset vehicle.mass_ration",
                        "/vehicle/mass_ration",
                        "unknown key; did you mean \"vehicle.mass_ratio\"?");
  expect_unset_rejected({}, {"vehicel.mass_ratio"}, "--unset vehicel.mass_ratio",
                        "/vehicel/mass_ratio",
                        "unknown section; did you mean \"vehicle.mass_ratio\"?");
  expect_unset_rejected({}, {"gravity"}, "--unset gravity", "/gravity",
                        "nothing to remove; did you mean \"gravity_m_s2\"?");
  expect_unset_rejected({"engine.jet_velocity_m_s=null"}, {}, "--set engine.jet_velocity_m_s=null",
                        "/engine/jet_velocity_m_s", "the spec has no such key, nothing to remove");
  // The unsets come first: a --set PATH=null of an unset key has nothing to remove.
  expect_unset_rejected({"vehicle.mass_ratio=null"}, {"vehicle.mass_ratio"},
                        "--set vehicle.mass_ratio=null", "/vehicle/mass_ratio",
                        "nothing to remove");
  // A removed required key is missing, as if the file lacked it.
  expect_unset_rejected({}, {"vehicle.mass_ratio"}, kSource, "/vehicle",
                        "give \"mass_ratio\" or \"propellant_mass_kg\"");
}

TEST(InputFile, InvalidUtf8IsFoundAtItsFirstByte) {
  // RFC 3629: ASCII, 2- to 4-byte sequences up to U+10FFFF; not a lone continuation byte, an
  // overlong form (C0 80, E0 80 80), a surrogate (ED A0 80), beyond U+10FFFF (F4 90 80 80), a
  // cut sequence, or a Latin-1 byte.
  EXPECT_EQ(invalid_utf8_offset(""), std::nullopt);
  EXPECT_EQ(invalid_utf8_offset("M1670 Caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9A\x80 \xF4\x8F\xBF\xBF"),
            std::nullopt);
  const std::pair<const char*, std::size_t> bad[] = {
      {"ab\x80", 2},        {"a\xC0\x80", 1},        {"\xE0\x80\x80", 0},
      {"x\xED\xA0\x80", 1}, {"\xF4\x90\x80\x80", 0}, {"Caf\xC3", 3},
      {"Caf\xE9 ok", 3},    {"\xE2\x82x", 0},        {"\xFF", 0}};
  for (const auto& [text, at] : bad)
    EXPECT_EQ(invalid_utf8_offset(text), std::optional<std::size_t>(at)) << text;
}

TEST(SpecFile, ErrorsInAFileNameTheFile) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("apogee-test-spec-" +
                     std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + ".json");
  Json j = base();
  j["vehicle"]["mass_ratio"] = 0.5;
  {
    std::ofstream out(path);
    out << j.dump(2);
  }
  try {
    Spec::from_file(path.string());
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.source(), path.string());
    EXPECT_EQ(std::string(e.what()).rfind(path.string() + ": /vehicle/mass_ratio: value 0.5: ", 0),
              0u)
        << e.what();
  }
  std::filesystem::remove(path);
}

// ---- units and alternatives mean the same ------------------------------------------------------

void expect_same_case(const CaseSpec& a, const CaseSpec& b) {
  EXPECT_DOUBLE_EQ(a.dry_mass_kg, b.dry_mass_kg);
  EXPECT_DOUBLE_EQ(a.launch_mass_kg, b.launch_mass_kg);
  EXPECT_DOUBLE_EQ(a.diameter_m, b.diameter_m);
  EXPECT_DOUBLE_EQ(a.drag_coefficient, b.drag_coefficient);
  EXPECT_DOUBLE_EQ(a.jet_velocity_m_s, b.jet_velocity_m_s);
  EXPECT_DOUBLE_EQ(a.air_density_kg_m3, b.air_density_kg_m3);
  EXPECT_DOUBLE_EQ(a.gravity_m_s2, b.gravity_m_s2);
  EXPECT_EQ(a.air_pressure_Pa.has_value(), b.air_pressure_Pa.has_value());
  if (a.air_pressure_Pa && b.air_pressure_Pa) {
    EXPECT_DOUBLE_EQ(*a.air_pressure_Pa, *b.air_pressure_Pa);
  }
  EXPECT_EQ(a.air_temperature_K.has_value(), b.air_temperature_K.has_value());
  if (a.air_temperature_K && b.air_temperature_K) {
    EXPECT_DOUBLE_EQ(*a.air_temperature_K, *b.air_temperature_K);
  }
  ASSERT_EQ(a.chamber.has_value(), b.chamber.has_value());
  if (a.chamber) {
    EXPECT_DOUBLE_EQ(a.chamber->pressure_Pa, b.chamber->pressure_Pa);
    EXPECT_DOUBLE_EQ(a.chamber->temperature_K, b.chamber->temperature_K);
    EXPECT_DOUBLE_EQ(a.chamber->gamma, b.chamber->gamma);
    EXPECT_DOUBLE_EQ(a.chamber->gas_constant_J_kgK, b.chamber->gas_constant_J_kgK);
  }
  EXPECT_EQ(a.solver.intervals, b.solver.intervals);
  EXPECT_DOUBLE_EQ(a.solver.correction.phi_r, b.solver.correction.phi_r);
  EXPECT_DOUBLE_EQ(a.solver.correction.c_a, b.solver.correction.c_a);
  EXPECT_DOUBLE_EQ(a.solver.search.xtol_rel, b.solver.search.xtol_rel);
}

TEST(SpecUnits, AmbientPressureAtmEqualsPa) {
  Json pa = base();
  pa["atmosphere"].erase("pressure_atm");
  pa["atmosphere"]["pressure_Pa"] = 101325;
  const CaseSpec a = accepted(base()).at(0).spec;
  const CaseSpec b = accepted(pa).at(0).spec;
  expect_same_case(a, b);
  EXPECT_DOUBLE_EQ(*a.air_pressure_Pa, 101325.0);
  EXPECT_NEAR(a.air_density_kg_m3, 101325.0 / (287.05 * 300.0), 1e-12);
}

TEST(SpecUnits, ChamberPressureAtmEqualsPa) {
  Json pa = base();
  pa["engine"].erase("chamber_pressure_atm");
  pa["engine"]["chamber_pressure_Pa"] = 100 * 101325.0;
  expect_same_case(accepted(base()).at(0).spec, accepted(pa).at(0).spec);
}

TEST(SpecUnits, PropellantMassGivesTheSameLaunchMass) {
  for (double r : {1.5, 4.0, 6.0, 8.0}) {
    Json j = base();
    j["vehicle"].erase("mass_ratio");
    j["vehicle"]["propellant_mass_kg"] = 200 * (r - 1);
    Json k = base();
    k["vehicle"]["mass_ratio"] = r;
    const CaseSpec a = accepted(j).at(0).spec;
    const CaseSpec b = accepted(k).at(0).spec;
    EXPECT_DOUBLE_EQ(a.launch_mass_kg, b.launch_mass_kg) << "r = " << r;
    EXPECT_DOUBLE_EQ(a.propellant_mass_kg(), 200 * (r - 1));
    expect_same_case(a, b);
  }
}

// ---- lists and ranges expand in the documented order -------------------------------------------

TEST(SpecSweep, CartesianProductFirstSweptLeafInSchemaOrderSlowest) {
  Json j = base();
  // Written out of schema order: the order of the sweep is the schema's, not the file's.
  j["solver"]["intervals"] = {{"from", 100}, {"to", 300}, {"step", 100}};
  j["vehicle"] = {{"diameter_m", Json::array({0.3, 0.4})},
                  {"dry_mass_kg", 200},
                  {"drag_coefficient", 0.9},
                  {"mass_ratio", Json::array({6, 4})}};
  const Spec s = accepted(j);
  ASSERT_EQ(s.case_count(), 12u);
  EXPECT_EQ(s.swept_paths(), (std::vector<std::string>{"vehicle.mass_ratio", "vehicle.diameter_m",
                                                       "solver.intervals"}));
  const double ratios[] = {6, 4};
  const double diameters[] = {0.3, 0.4};
  const int intervals[] = {100, 200, 300};
  for (std::size_t i = 0; i < 12; ++i) {
    SCOPED_TRACE(i);
    const Case c = s.at(i);
    EXPECT_EQ(c.index, i);
    ASSERT_EQ(c.parameters.size(), 3u);
    EXPECT_EQ(c.parameters[0].first, "vehicle.mass_ratio");
    EXPECT_EQ(c.parameters[1].first, "vehicle.diameter_m");
    EXPECT_EQ(c.parameters[2].first, "solver.intervals");
    EXPECT_EQ(c.parameters[0].second, ratios[i / 6]);
    EXPECT_EQ(c.parameters[1].second, diameters[(i / 3) % 2]);
    EXPECT_EQ(c.parameters[2].second, intervals[i % 3]);
    EXPECT_EQ(c.spec.launch_mass_kg, 200 * ratios[i / 6]);
    EXPECT_EQ(c.spec.diameter_m, diameters[(i / 3) % 2]);
    EXPECT_EQ(c.spec.solver.intervals, intervals[i % 3]);
  }
}

TEST(SpecSweep, SingleValuesAndOneElementListsAreNotSwept) {
  Json j = base();
  j["vehicle"]["mass_ratio"] = Json::array({5});
  j["vehicle"]["diameter_m"] = {{"from", 0.3}, {"to", 0.3}, {"step", 1}};
  const Spec s = accepted(j);
  EXPECT_EQ(s.case_count(), 1u);
  EXPECT_TRUE(s.swept_paths().empty());
  EXPECT_TRUE(s.at(0).parameters.empty());
  EXPECT_EQ(s.at(0).spec.launch_mass_kg, 1000.0);
  EXPECT_EQ(s.at(0).spec.diameter_m, 0.3);
}

TEST(SpecSweep, RangeValuesAreFromPlusIStepWithToIncluded) {
  Json j = base();
  j["vehicle"]["mass_ratio"] = {{"from", 2}, {"to", 3}, {"step", 0.1}};
  const Spec s = accepted(j);
  ASSERT_EQ(s.case_count(), 11u);
  for (std::size_t i = 0; i < 11; ++i) {
    EXPECT_EQ(s.at(i).parameters[0].second, 2.0 + static_cast<double>(i) * 0.1) << i;
  }
  EXPECT_EQ(s.at(10).parameters[0].second, 3.0);
}

TEST(SpecSweep, RangeToIncludedDespiteRounding) {
  // (1.3 - 1.1) / 0.1 is 1.9999999999999996 in doubles: 1.3 must still be the third value.
  Json j = base();
  j["vehicle"]["mass_ratio"] = {{"from", 1.1}, {"to", 1.3}, {"step", 0.1}};
  const Spec s = accepted(j);
  ASSERT_EQ(s.case_count(), 3u);
  EXPECT_NEAR(s.at(2).parameters[0].second, 1.3, 1e-12);
}

TEST(SpecSweep, RangeEndsAtTheLastStepBelowTo) {
  Json j = base();
  j["vehicle"]["mass_ratio"] = {{"from", 2}, {"to", 3}, {"step", 0.3}};
  const Spec s = accepted(j);
  ASSERT_EQ(s.case_count(), 4u);
  EXPECT_EQ(s.at(3).parameters[0].second, 2.0 + 3 * 0.3);
}

TEST(SpecSweep, ResolvedHoldsDefaultsAndValues) {
  Json j = base();
  j["vehicle"]["mass_ratio"] = {4, 6};
  const Spec s = accepted(j);
  const Json& r = s.resolved();
  EXPECT_EQ(r["vehicle"]["mass_ratio"], Json::array({4.0, 6.0}));
  EXPECT_EQ(r["solver"]["intervals"].get<double>(), 100.0);
}

TEST(SpecSweep, ChamberPressureRuleHoldsWhenEverySweptCaseIsAboveAmbient) {
  Json j = base();
  j["engine"]["chamber_pressure_atm"] = {2, 50, 100};
  j["atmosphere"]["pressure_atm"] = {0.5, 1, 1.9};
  EXPECT_EQ(accepted(j).case_count(), 9u);
}

TEST(SpecRange, OneExpanderFromPlusIStepWithTheLeafLimit) {
  // The decimal grid values: 1.1 + 2 x 0.1 is 1.3000000000000003 in doubles, 1.3 as written.
  EXPECT_EQ(expand_range(1.1, 1.3, 0.1), (std::vector<double>{1.1, 1.2, 1.3}));
  EXPECT_EQ(expand_range(2, 2, 1), std::vector<double>{2.0});
  EXPECT_EQ(range_problem(0, 1, 0), RangeProblem::kStepNotPositive);
  EXPECT_EQ(range_problem(1, 0, 1), RangeProblem::kToBelowFrom);
  const auto limit = static_cast<double>(kMaxValuesPerLeaf);
  EXPECT_EQ(range_problem(0, limit, 1), RangeProblem::kTooManyValues);
  EXPECT_FALSE(range_problem(0, limit - 1, 1));
  EXPECT_THROW(expand_range(0, 1, -1), std::invalid_argument);
}

TEST(SpecRange, NoValueLeavesTheRangeNorOverflows) {
  // TO is taken within 1e-9 steps: the last value from + step rounds past TO, here past the
  // largest double to inf (exit 3 "a result is not a finite number" before); it is TO itself.
  const double top = std::numeric_limits<double>::max();
  const double step = (top - 1e308) * (1 + 1e-10);
  ASSERT_TRUE(std::isinf(1e308 + step));
  EXPECT_EQ(expand_range(1e308, top, step), (std::vector<double>{1e308, top}));
  // Below the top likewise: 1 + 3 x (1/3 + 1e-12) is past 2 by 3e-12, 2 is the last value.
  EXPECT_EQ(expand_range(1, 2, 1.0 / 3 + 1e-12).back(), 2.0);
}

TEST(SpecRange, ValuesAreTheDecimalGridValues) {
  EXPECT_EQ(expand_range(0.1, 0.4, 0.1), (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(expand_range(-0.3, 0.3, 0.1),
            (std::vector<double>{-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3}));
  EXPECT_EQ(expand_range(2, 10, 0.5).at(3), 3.5);  // exact values stay exact
  EXPECT_EQ(expand_range(1e-7, 3e-7, 1e-7), (std::vector<double>{1e-7, 2e-7, 3e-7}));
  EXPECT_EQ(expand_range(1500, 4500, 1500), (std::vector<double>{1500, 3000, 4500}));
  EXPECT_EQ(expand_range(0.95, 1.05, 0.01).at(5), 1.0);
  // Every value is the double nearest to the decimal FROM + i STEP.
  const std::vector<double> fine = expand_range(2, 10, 0.01);
  ASSERT_EQ(fine.size(), 801u);
  for (std::size_t i = 0; i < fine.size(); ++i) {
    EXPECT_EQ(fine[i], std::stod(fmt::format("{}.{:02}", 2 + i / 100, i % 100))) << i;
  }
  // The count rule is unchanged: TO included when it falls on the grid (within 1e-9 steps).
  EXPECT_EQ(expand_range(0.1, 0.45, 0.1).size(), 4u);
  EXPECT_EQ(expand_range(0.1, 0.5, 0.1).size(), 5u);
  // No short decimal form within reach (10^-30 units): FROM + i STEP in doubles.
  const std::vector<double> tiny = expand_range(1, 1 + 3e-30, 1e-30);
  for (std::size_t i = 0; i < tiny.size(); ++i) {
    EXPECT_EQ(tiny[i], 1 + static_cast<double>(i) * 1e-30) << i;
  }
  // Whole numbers beyond 2^53: FROM + i STEP in doubles.
  const std::vector<double> big = expand_range(1e300, 1.5e300, 1e299);
  ASSERT_EQ(big.size(), 6u);
  EXPECT_EQ(big[5], 1e300 + 5 * 1e299);
}

TEST(SpecRange, SweptValuesArePrintedAsWritten) {
  Json j = base();
  j["vehicle"]["drag_coefficient"] = {{"from", 0.1}, {"to", 0.4}, {"step", 0.1}};
  for (const Spec& spec :
       {accepted(j), accepted(base(), {"vehicle.drag_coefficient=0.1:0.4:0.1"})}) {
    ASSERT_EQ(spec.case_count(), 4u);
    std::vector<std::string> shown;
    for (std::size_t i = 0; i < spec.case_count(); ++i) {
      shown.push_back(Json(spec.at(i).parameters[0].second).dump());
    }
    EXPECT_EQ(shown, (std::vector<std::string>{"0.1", "0.2", "0.3", "0.4"}));
  }
}

TEST(SpecRange, SpecRangesAndSetRangesAreExpandedAlike) {
  Json j = base();
  j["vehicle"]["mass_ratio"] = {{"from", 2}, {"to", 3}, {"step", 0.25}};
  const Spec from_spec = accepted(j);
  const Spec from_set = accepted(base(), {"vehicle.mass_ratio=2:3:0.25"});
  const std::vector<double> expected = expand_range(2, 3, 0.25);
  ASSERT_EQ(from_spec.case_count(), expected.size());
  ASSERT_EQ(from_set.case_count(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(from_spec.at(i).parameters[0].second, expected[i]);
    EXPECT_EQ(from_set.at(i).parameters[0].second, expected[i]);
  }
}

TEST(SpecDefaults, AreReadFromTheStructsTheyBelongTo) {
  const SolverSettings solver;
  const ModelSpec models;
  const PaperDefaults paper;
  EXPECT_EQ(spec_default("solver.intervals"), solver.intervals);
  EXPECT_EQ(spec_default("solver.phi_r"), solver.correction.phi_r);
  EXPECT_EQ(spec_default("solver.c_a"), solver.correction.c_a);
  EXPECT_EQ(spec_default("solver.xtol_rel"), solver.search.xtol_rel);
  EXPECT_EQ(spec_default("solver.rtol"), models.rtol);
  EXPECT_EQ(spec_default("solver.atol_m"), models.atol);
  EXPECT_EQ(spec_default("atmosphere.scale_height_m"), models.scale_height_m);
  EXPECT_EQ(spec_default("atmosphere.launch_altitude_m"), models.launch_altitude_m);
  EXPECT_EQ(spec_default("gravity.surface_m_s2"), models.surface_gravity_m_s2);
  EXPECT_EQ(spec_default("gravity.radius_m"), models.planet_radius_m);
  EXPECT_EQ(spec_default("engine.gamma"), paper.gamma);
  EXPECT_EQ(spec_default("engine.gas_constant_J_kgK"), paper.jet_gas_constant_J_kgK);
  EXPECT_EQ(spec_default("atmosphere.gas_constant_J_kgK"), paper.air_gas_constant_J_kgK);
  EXPECT_EQ(spec_default("gravity_m_s2"), paper.gravity_m_s2);
  EXPECT_FALSE(spec_default("vehicle.dry_mass_kg"));
  EXPECT_FALSE(spec_default("no.such_leaf"));
}

TEST(SpecDefaults, FillTheResolvedSpecAndTheCase) {
  Json j = base();
  j["engine"].erase("gamma");
  j["solver"].erase("intervals");
  const Spec s = accepted(j);
  const Json& r = s.resolved();
  for (const char* key : {"intervals", "phi_r", "c_a", "xtol_rel"}) {
    EXPECT_EQ(r["solver"][key].get<double>(), *spec_default(std::string("solver.") + key)) << key;
  }
  EXPECT_EQ(r["engine"]["gamma"].get<double>(), PaperDefaults{}.gamma);
  const CaseSpec c = s.at(0).spec;
  EXPECT_EQ(c.solver.intervals, SolverSettings{}.intervals);
  EXPECT_EQ(c.chamber->gamma, PaperDefaults{}.gamma);
}

// ---- --set overrides ---------------------------------------------------------------------------

TEST(SpecSet, RangeListAndScalarOverrides) {
  const Spec range = Spec::from_text(base().dump(), kSource, {"vehicle.mass_ratio=2:10:0.5"});
  ASSERT_EQ(range.case_count(), 17u);
  EXPECT_EQ(range.swept_paths(), std::vector<std::string>{"vehicle.mass_ratio"});
  for (std::size_t i = 0; i < 17; ++i) {
    EXPECT_EQ(range.at(i).parameters[0].second, 2.0 + 0.5 * static_cast<double>(i));
  }
  const Spec list = Spec::from_text(base().dump(), kSource, {"vehicle.mass_ratio=3,5,7"});
  ASSERT_EQ(list.case_count(), 3u);
  EXPECT_EQ(list.at(2).spec.launch_mass_kg, 1400.0);
  const Spec scalar =
      Spec::from_text(base().dump(), kSource, {"vehicle.drag_coefficient=0", "gravity_m_s2=9.81"});
  EXPECT_EQ(scalar.at(0).spec.drag_coefficient, 0.0);
  EXPECT_EQ(scalar.at(0).spec.gravity_m_s2, 9.81);
}

TEST(SpecSet, PaperDefaultWithOverrides) {
  const Spec s = Spec::paper_default({"vehicle.mass_ratio=2:10:0.5", "solver.intervals=50"});
  EXPECT_EQ(s.case_count(), 17u);
  EXPECT_EQ(s.at(0).spec.solver.intervals, 50);
}

TEST(SpecSet, LaterOverrideWins) {
  const Spec s =
      Spec::from_text(base().dump(), kSource, {"vehicle.mass_ratio=3", "vehicle.mass_ratio=5"});
  EXPECT_EQ(s.case_count(), 1u);
  EXPECT_EQ(s.at(0).spec.launch_mass_kg, 1000.0);
}

TEST(SpecSet, OverrideCreatesAMissingSection) {
  Json j = base();
  j.erase("solver");
  const Spec s = accepted(j, {"solver.intervals=50"});
  EXPECT_EQ(s.at(0).spec.solver.intervals, 50);
}

TEST(SpecSet, OverrideCanCompleteASpec) {
  Json j = base();
  j["vehicle"].erase("mass_ratio");
  EXPECT_EQ(accepted(j, {"vehicle.mass_ratio=4,8"}).case_count(), 2u);
}

TEST(SpecSet, BadPathsNameTheSetAndSuggest) {
  const std::string text = base().dump();
  expect_rejected(text, "/vehicle/mas_ratio", "unknown key; did you mean \"vehicle.mass_ratio\"?",
                  {"vehicle.mas_ratio=3"}, "--set vehicle.mas_ratio=3");
  expect_rejected(text, "/vehical/mass_ratio",
                  "unknown section; did you mean \"vehicle.mass_ratio\"?", {"vehical.mass_ratio=3"},
                  "--set vehical.mass_ratio=3");
  expect_rejected(text, "/vehicle/nope", "unknown key", {"vehicle.nope=3"}, "--set vehicle.nope=3");
  expect_rejected(text, "/solver/interval", "did you mean \"solver.intervals\"?",
                  {"solver.interval=50"}, "--set solver.interval=50");
  // A retired key says what replaced it, not a near miss.
  expect_rejected(text, "/solver/simpson_panels", "no longer a setting",
                  {"solver.simpson_panels=64"}, "--set solver.simpson_panels=64");
}

// A key given without its section: the section should be suggested.
TEST(SpecSet, KeyWithoutSectionSuggestsTheDottedPath) {
  expect_rejected(base().dump(), "/mass_ratio", "did you mean \"vehicle.mass_ratio\"?",
                  {"mass_ratio=3"}, "--set mass_ratio=3");
}

TEST(SpecSet, MalformedAssignments) {
  const std::string text = base().dump();
  expect_rejected(text, "", "an override is written PATH=VALUE", {"vehicle.mass_ratio"},
                  "--set vehicle.mass_ratio");
  expect_rejected(text, "", "an override is written PATH=VALUE", {"=3"}, "--set =3");
}

TEST(SpecSet, BadValuesNameTheSet) {
  const std::string text = base().dump();
  expect_rejected(text, "/vehicle/mass_ratio", "value 0.5: mass_ratio must be > 1",
                  {"vehicle.mass_ratio=0.5"}, "--set vehicle.mass_ratio=0.5");
  expect_rejected(text, "/vehicle/mass_ratio", "expected a number", {"vehicle.mass_ratio=abc"},
                  "--set vehicle.mass_ratio=abc");
  expect_rejected(text, "/vehicle/mass_ratio", "expected a number", {"vehicle.mass_ratio="},
                  "--set vehicle.mass_ratio=");
  expect_rejected(text, "/vehicle/mass_ratio", "a range is written FROM:TO:STEP",
                  {"vehicle.mass_ratio=2:10"}, "--set vehicle.mass_ratio=2:10");
  expect_rejected(text, "/vehicle/mass_ratio", "expected a number", {"vehicle.mass_ratio=2:x:1"},
                  "--set vehicle.mass_ratio=2:x:1");
  expect_rejected(text, "/vehicle/mass_ratio", "expected a number", {"vehicle.mass_ratio=4,,6"},
                  "--set vehicle.mass_ratio=4,,6");
  expect_rejected(text, "/vehicle/mass_ratio/step", "a range step must be > 0",
                  {"vehicle.mass_ratio=2:10:0"}, "--set vehicle.mass_ratio=2:10:0");
  expect_rejected(text, "/vehicle/mass_ratio/to", "a range needs to >= from",
                  {"vehicle.mass_ratio=10:2:1"}, "--set vehicle.mass_ratio=10:2:1");
  expect_rejected(text, "/vehicle/mass_ratio", "a leaf may have at most 10000000",
                  {"vehicle.mass_ratio=2:1e9:1"}, "--set vehicle.mass_ratio=2:1e9:1");
  expect_rejected(text, "/solver/intervals", "whole number", {"solver.intervals=2.5"},
                  "--set solver.intervals=2.5");
  expect_rejected(text, "/engine/chamber_pressure_atm", "must exceed the ambient pressure",
                  {"engine.chamber_pressure_atm=0.5"}, "--set engine.chamber_pressure_atm=0.5");
}

TEST(SpecSet, ErrorsOfTheFileStillNameTheFile) {
  Json j = base();
  j["vehicle"]["diameter_m"] = 0;
  expect_rejected(j.dump(), "/vehicle/diameter_m", "must be > 0", {"vehicle.mass_ratio=5"},
                  kSource);
}

// The conflict is created by the --set: the message should say so.
TEST(SpecSet, ConflictCreatedBySetNamesTheSet) {
  try {
    Spec::from_text(base().dump(), kSource, {"vehicle.propellant_mass_kg=600"});
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.pointer(), "/vehicle");
    EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--set vehicle.propellant_mass_kg=600"), std::string::npos)
        << e.what();
  }
}

// ---- the embedded default is configs/paper.json ------------------------------------------------

TEST(SpecPaper, DefaultEqualsConfigsPaperJsonCaseByCase) {
  const std::string path = std::string(APOGEE_SOURCE_DIR) + "/configs/paper.json";
  const Spec file = Spec::from_file(path);
  const Spec embedded = Spec::paper_default();
  EXPECT_EQ(file.source(), path);
  ASSERT_EQ(embedded.case_count(), 3u);
  ASSERT_EQ(file.case_count(), embedded.case_count());
  EXPECT_EQ(file.swept_paths(), embedded.swept_paths());
  EXPECT_EQ(file.resolved(), embedded.resolved());
  EXPECT_EQ(Json::parse(slurp(path)), Json::parse(Spec::paper_default_text()));
  const double ratios[] = {4, 6, 8};
  for (std::size_t i = 0; i < embedded.case_count(); ++i) {
    SCOPED_TRACE(i);
    const Case a = file.at(i);
    const Case b = embedded.at(i);
    EXPECT_EQ(a.parameters, b.parameters);
    expect_same_case(a.spec, b.spec);
    EXPECT_EQ(b.spec.launch_mass_kg, 200 * ratios[i]);
    EXPECT_EQ(b.spec.solver.intervals, 100);
  }
}

// ---- closest_name -------------------------------------------------------------------------------

TEST(ClosestName, SuggestsOnlyCloseNames) {
  const std::vector<std::string> keys{"dry_mass_kg", "mass_ratio", "propellant_mass_kg",
                                      "diameter_m", "drag_coefficient"};
  EXPECT_EQ(closest_name("mass_ratoi", keys), "mass_ratio");
  EXPECT_EQ(closest_name("MASS_RATIO", keys), "mass_ratio");
  EXPECT_EQ(closest_name("diameter", keys), "diameter_m");
  EXPECT_EQ(closest_name("drag_coeff", keys), "drag_coefficient");
  EXPECT_EQ(closest_name("zzz", keys), "");
  EXPECT_EQ(closest_name("temperature", keys), "");
  EXPECT_EQ(closest_name("anything", {}), "");
}

}  // namespace
}  // namespace apogee

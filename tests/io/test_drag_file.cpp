// Drag curves from files (io/drag_file.hpp): the three forms (RocketPy's two columns, the same
// under a header, OpenRocket's named columns) read into the rows the inline table gives, in the
// spec as vehicle.drag_coefficient (relative to the spec's folder, or the current directory for
// --set); every broken rule named FILE:LINE.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apogee/core/error.hpp"
#include "apogee/io/drag_file.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/models/flight_model.hpp"

namespace apogee {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// The rows every form below writes, as the inline table gives them (JSON's numbers).
const std::vector<double> kMach = {0, 0.35, 0.8, 1.05, 1.2, 3.1};
const std::vector<double> kCd = {0.42, 0.4, 0.45, 0.71, 0.66, 0.38};

constexpr const char* kRocketPy = "0,0.42\n0.35,0.4\n0.8,0.45\n1.05,0.71\n1.2,0.66\n3.1,0.38\n";
constexpr const char* kHeaded =
    "# a Cd curve\nMach, Cd\n0, 0.42\n0.35, 0.4\n\n0.8, 0.45\n1.05, 0.71\n1.2, 0.66\n3.1, 0.38\n";
// OpenRocket's export: a byte-order mark, CRLF, the header as a comment with units in
// parentheses (a zero-width space inside them), event comments after it, other columns.
constexpr const char* kOpenRocket =
    "\xEF\xBB\xBF# Simulation 1\r\n"
    "# Time (s),Altitude (m),Mach number (\xE2\x80\x8B),"
    "Drag coefficient (\xE2\x80\x8B),Thrust (N)\r\n"
    "# Event IGNITION occurred at t=0 seconds\r\n"
    "0,0,0,0.42,10\r\n0.1,1,0.35,0.4,12\r\n0.2,4,0.8,0.45,NaN\r\n"
    "# Event BURNOUT occurred at t=0.25 seconds\r\n"
    "0.3,9,1.05,0.71,0\r\n0.4,16,1.2,0.66,0\r\n0.5,25,3.1,0.38,0\r\n";

void expect_rows(const DragFile& f) {
  EXPECT_EQ(f.mach, kMach);
  EXPECT_EQ(f.cd, kCd);
}

TEST(DragFile, TheThreeFormsGiveTheInlineTablesRows) {
  expect_rows(parse_drag_file(kRocketPy, "rocketpy.csv"));
  expect_rows(parse_drag_file(kHeaded, "headed.csv"));
  expect_rows(parse_drag_file(kOpenRocket, "openrocket.csv"));
  // Headers in other cases and with units; the columns in either order.
  const DragFile swapped = parse_drag_file("CD (-),MACH\n0.5,0\n0.6,2\n", "s.csv");
  EXPECT_EQ(swapped.mach, (std::vector<double>{0, 2}));
  EXPECT_EQ(swapped.cd, (std::vector<double>{0.5, 0.6}));
}

// The message of parse_drag_file on `text`, which must throw.
std::string refusal(const std::string& text) {
  try {
    parse_drag_file(text, "cd.csv");
  } catch (const SpecError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return "";
}

TEST(DragFile, EveryBrokenRuleNamesTheFileAndTheLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0,0.4\n1,0.5\n0.5,0.6\n",
       "cd.csv:3: Mach numbers must be strictly increasing (Mach 0.5, Cd 0.6)"},
      {"mach,cd\n0,0.4\n1,-0.5\n", "cd.csv:3: drag coefficients must be finite and >= 0"},
      {"mach,cd\n-1,0.4\n1,0.5\n", "cd.csv:2: Mach numbers must be finite and >= 0"},
      {"# Time (s),Mach number,Drag coeff\n0,0,0.4\n1,1,0.5\n",
       "cd.csv:1: the header names no drag coefficient column"},
      {"speed,cd\n0,0.4\n1,0.5\n", "cd.csv:1: the header names no Mach column"},
      {"mach,cd,mach\n0,0.4,0\n", "cd.csv:1: two Mach columns (fields 1 and 3)"},
      {"0,0.4\n1,abc\n", "cd.csv:2: Cd \"abc\" is not a finite number"},
      {"mach,cd\n0,0.4\nx,0.5\n", "cd.csv:3: Mach \"x\" is not a finite number"},
      {"0,0.4\n1,nan\n", "cd.csv:2: Cd \"nan\" is not a finite number"},
      {"0,0.4\n1,0.5,7\n", "cd.csv:2: expected a row \"mach,cd\" (2 numbers), got 3 fields"},
      {"Mach number,Drag coefficient,t\n0,0.4,1\n1,0.5\n",
       "cd.csv:3: expected 3 fields, as the header (line 1) names, got 2"},
      {"mach,cd\n0,0.4\n", "cd.csv:1: a Cd table needs at least 2 rows"},
      {"", "cd.csv:1: no rows: the file holds only comments or blank lines"},
      {"# only\n\n# comments\n", "cd.csv:1: no rows"},
      {"0,0.4\n1,\"0.5\n", "cd.csv: malformed CSV at line 2, column 3"},
      {std::string("0,0.4\n1,0.5\0\n", 13), "cd.csv:2: a NUL byte at byte offset 11"},
  };
  for (const auto& [text, expected] : cases) {
    EXPECT_NE(refusal(text).find(expected), std::string::npos)
        << "file: " << text << "\nmessage: " << refusal(text) << "\nexpected: " << expected;
  }
}

// A spec in `dir` flying the Cd of `drag` (a number, an inline table or a path).
std::string spec_text(const Json& drag) {
  Json j = Json::parse(R"({
    "vehicle": { "dry_mass_kg": 20, "propellant_mass_kg": 10, "diameter_m": 0.15 },
    "engine": { "isp_s": 200 },
    "atmosphere": { "model": "us1976" }
  })");
  j["vehicle"]["drag_coefficient"] = drag;
  return j.dump();
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("apogee-drag-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path / "aero"); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  TempDir(TempDir&&) = delete;
  TempDir& operator=(TempDir&&) = delete;
  ~TempDir() { fs::remove_all(path); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name, std::ios::binary) << text;
  }
};

TEST(DragFile, InTheSpecItIsTheInlineTable) {
  const TempDir dir;
  dir.write("aero/openrocket.csv", kOpenRocket);
  const Spec inline_table =
      Spec::from_text(spec_text({{"mach", kMach}, {"cd", kCd}}), (dir.path / "r.json").string());
  // Relative to the spec's folder; the resolved spec names the file as given.
  const Spec from_file =
      Spec::from_text(spec_text("aero/openrocket.csv"), (dir.path / "r.json").string());
  EXPECT_EQ(from_file.resolved()["vehicle"]["drag_coefficient"], "aero/openrocket.csv");
  const CaseSpec a = inline_table.at(0).spec, b = from_file.at(0).spec;
  EXPECT_EQ(a.models.cd_mach, b.models.cd_mach);
  EXPECT_EQ(a.models.cd_table, b.models.cd_table);
  EXPECT_EQ(a.drag_coefficient, b.drag_coefficient);
  EXPECT_FALSE(b.is_paper_model());
  for (double mach : {0.0, 0.5, 1.1, 2.0, 5.0})
    EXPECT_EQ(flight_model(a).drag->at(mach), flight_model(b).drag->at(mach)) << mach;
  // --set: relative to the current directory, so here an absolute path.
  const Spec set =
      Spec::from_text(spec_text(0.5), (dir.path / "r.json").string(),
                      {"vehicle.drag_coefficient=" + (dir.path / "aero/openrocket.csv").string()});
  EXPECT_EQ(set.at(0).spec.models.cd_table, kCd);
}

TEST(DragFile, InTheSpecItsErrorsNameTheFileOrThePointer) {
  const TempDir dir;
  dir.write("bad.csv", "mach,cd\n0,0.4\n0,0.5\n");
  const std::string spec = (dir.path / "r.json").string();
  try {
    Spec::from_text(spec_text("bad.csv"), spec);
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.source(), (dir.path / "bad.csv").string() + ":3");
    EXPECT_NE(std::string(e.what()).find("strictly increasing"), std::string::npos) << e.what();
  }
  try {
    Spec::from_text(spec_text("missing.csv"), spec);
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.pointer(), "/vehicle/drag_coefficient");
    EXPECT_NE(std::string(e.what()).find("the Cd(Mach) file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  try {
    Spec::from_text(spec_text(""), spec);
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("a non-empty string"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace apogee

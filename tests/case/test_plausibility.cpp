// Notes on unusual values (include/apogee/case/plausibility.hpp): a unit slip is named, a usual
// rocket gets no note.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apogee/case/plausibility.hpp"

namespace apogee {
namespace {

bool has(const std::vector<std::string>& notes, const std::string& fragment) {
  for (const auto& n : notes)
    if (n.find(fragment) != std::string::npos)
      return true;
  return false;
}

TEST(Plausibility, UsualRocketsGetNoNote) {
  // The paper's 200 kg at 0.3 m, a 12 kg 98 mm motor rocket, a 1 t liquid concept at 0.5 m.
  EXPECT_TRUE(plausibility_notes({0.3}, {200}).empty());
  EXPECT_TRUE(plausibility_notes({0.098}, {12}).empty());
  EXPECT_TRUE(plausibility_notes({0.5}, {1000}).empty());
  EXPECT_TRUE(plausibility_notes({}, {1e9}).empty());  // no diameter: nothing to compare
}

TEST(Plausibility, ADiameterInMillimetresIsNamed) {
  const auto notes = plausibility_notes({0.1, 98}, {12});
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_TRUE(has(notes, "vehicle.diameter_m is 98 m")) << notes[0];
  EXPECT_TRUE(has(notes, "give 0.098")) << notes[0];
  EXPECT_TRUE(plausibility_notes({kUnusualDiameter_m}, {}).empty());  // the limit itself is usual
}

TEST(Plausibility, ADryMassHeavierThanSolidSteelIsNamed) {
  // 20 diameters of solid steel at 98 mm: 7850 pi/4 0.098^2 1.96 = 115.9 kg.
  const double steel_kg = 7850 * std::numbers::pi / 4 * 0.098 * 0.098 * 1.96;
  EXPECT_TRUE(plausibility_notes({0.098}, {0.999 * steel_kg}).empty());
  const auto notes = plausibility_notes({0.098}, {12000});
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_TRUE(has(notes, "vehicle.dry_mass_kg 12000 kg")) << notes[0];
  EXPECT_TRUE(has(notes, "(116 kg)")) << notes[0];
  // Swept: the heaviest mass against the narrowest diameter.
  EXPECT_EQ(plausibility_notes({0.5, 0.098}, {12, 200}).size(), 1u);
}

}  // namespace
}  // namespace apogee

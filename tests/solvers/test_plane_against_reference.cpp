// The library's flight in the launch plane (solvers/plane_flight.hpp) against the independent
// integration of tests/support/plane_reference.hpp, on the cases of issue 34: apogee, downrange
// at apogee, rail exit speed and impact range within 1e-6 relative. Basis: the reference is
// within 1.2e-11 of the exact flight (its own convergence test); the library integrates at
// solver.rtol 1e-10, atol 1e-8 per step (a few thousand steps: 1e-7 of a 5 km apogee at worst
// if every step's error added up with one sign; measured below 1e-8), and both locate their
// events to the last bits of the step, so 1e-6 holds with a margin of 100 over the measured gap.

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "apogee/case/case_spec.hpp"
#include "apogee/case/general_optimum.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/solvers/plane_flight.hpp"
#include "support/plane_reference.hpp"

namespace apogee {
namespace {

namespace ref = testing_support;

// The case's spec, as a user writes it: the reference case in the spec's keys.
std::string spec_text(const ref::PlaneReferenceCase& c) {
  const std::string engine =
      c.constant_flow ? R"("jet_velocity_m_s": 2000)"
                      : fmt::format(R"("thrust_curve": "{}/configs/motors/Cesaroni_M1670.eng")",
                                    APOGEE_SOURCE_DIR);
  const std::string mass = c.constant_flow ? R"("dry_mass_kg": 10.13, "propellant_mass_kg": 3.101)"
                                           : R"("dry_mass_kg": 8)";
  const std::string stability =
      c.point_mass ? ""
                   : fmt::format(R"(, "normal_force_slope_per_rad": {}, "static_margin_cal": {}, )"
                                 R"("pitch_damping_m2": {:.17g}, "pitch_inertia_kg_m2": {:.17g})",
                                 ref::kCaseNormalForceSlope_per_rad, ref::kCaseStaticMargin_cal,
                                 ref::kCasePitchDamping_m2, ref::kCasePitchInertia_kg_m2);
  const std::string wind =
      c.wind_table ? R"({"altitude_m": [0, 200, 1000, 3000], "speed_m_s": [3, 5, 8, 12]})"
                   : fmt::format("{}", c.wind_m_s);
  return fmt::format(
      R"({{"vehicle": {{{}, "diameter_m": 0.098, "drag_coefficient": 0.5{}}},
           "engine": {{{}}},
           "atmosphere": {{"model": "us1976", "launch_altitude_m": 1400}},
           "gravity": {{"model": "inverse_square"}},
           "launch": {{"elevation_deg": {}, "rail_length_m": {}}},
           "wind": {{"speed_m_s": {}}}}})",
      mass, stability, engine, c.elevation_deg, c.rail_length_m, wind);
}

void expect_close(double library, double reference, const char* what, const char* name) {
  EXPECT_LE(std::abs(library - reference), 1e-6 * std::abs(reference))
      << name << ": " << what << " " << fmt::format("{:.12g} against {:.12g}", library, reference);
}

TEST(PlaneAgainstReference, EveryCaseOfTheIssueWithinOneMillionth) {
  for (const ref::PlaneReferenceCase& c : ref::kPlaneReferenceCases) {
    const CaseSpec spec = Spec::from_text(spec_text(c), c.name).at(0).spec;
    const PlaneBurn burn = c.constant_flow ? PlaneBurn{PlaneBurn::Law::kConstantFlow, 1.0, nullptr}
                                           : PlaneBurn{PlaneBurn::Law::kMotor, 1.0, &*spec.motor};
    const PlaneFlight lib = fly_plane(plane_model(spec), burn, adaptive_settings(spec));
    const ref::PlaneReferenceResult r = ref::fly_plane_reference(ref::plane_reference_input(c));
    expect_close(lib.trajectory.apogee_m, r.apogee_m, "apogee", c.name);
    expect_close(lib.downrange_at_apogee_m, r.downrange_at_apogee_m, "downrange at apogee", c.name);
    expect_close(lib.rail_exit_velocity_m_s, r.rail_exit_velocity_m_s, "rail exit speed", c.name);
    expect_close(lib.impact_range_m, r.impact_range_m, "impact range", c.name);
    EXPECT_NEAR(lib.rail_exit_time_s, r.rail_exit_time_s, 1e-6 * r.rail_exit_time_s) << c.name;
    EXPECT_NEAR(lib.flight_path_angle_at_burnout_deg, r.flight_path_angle_at_burnout_deg, 1e-6)
        << c.name;
  }
}

}  // namespace
}  // namespace apogee

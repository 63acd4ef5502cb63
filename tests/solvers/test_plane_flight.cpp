// The flight in the launch plane (solvers/plane_flight.hpp; docs/theory/plane.md): straight up it
// is the vertical flight, and the physics checks of issue 34 (elevation, rail, static margin,
// stiffness).

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apogee/case/case_spec.hpp"
#include "apogee/case/general_optimum.hpp"
#include "apogee/io/spec.hpp"
#include "apogee/solvers/adaptive_flight.hpp"
#include "apogee/solvers/motor_flight.hpp"
#include "apogee/solvers/plane_flight.hpp"

namespace apogee {
namespace {

// The M1670 rocket of the issue: 8 kg without the motor, 98 mm, Cd 0.5, from 1400 m.
CaseSpec m1670_case(std::vector<std::string> sets) {
  sets.insert(sets.begin(), {"vehicle.dry_mass_kg=8", "vehicle.diameter_m=0.098"});
  return Spec::from_file(std::string(APOGEE_SOURCE_DIR) + "/configs/motor_m1670.json", sets)
      .at(0)
      .spec;
}

// Stability keys of a plausible finned 98 mm rocket (CN_alpha of nose and fins, K_d of both).
const std::vector<std::string> kFinned = {
    "vehicle.normal_force_slope_per_rad=10", "vehicle.static_margin_cal=1.85",
    "vehicle.pitch_damping_m2=1.6", "vehicle.pitch_inertia_kg_m2=8"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

PlaneFlight fly_motor_plane(const CaseSpec& c, double time_scale = 1.0) {
  const PlaneBurn burn{PlaneBurn::Law::kMotor, time_scale, &*c.motor};
  return fly_plane(plane_model(c), burn, adaptive_settings(c));
}

double relative(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

// Straight up, the plane's integrator flies the vertical flight: the same equation in other
// coordinates, to the tolerance of the two integrations (rtol 1e-10 each; 1e-9 leaves a
// margin of 10 for their steps falling differently).
TEST(PlaneFlight, StraightUpIsTheVerticalMotorFlight) {
  for (const auto& sets : {std::vector<std::string>{}, kFinned}) {
    const CaseSpec c = m1670_case(sets);
    const MotorFlight vertical = fly_motor(flight_model(c), *c.motor, 1.0, adaptive_settings(c));
    const PlaneFlight plane = fly_motor_plane(c);
    EXPECT_LT(relative(plane.trajectory.apogee_m, vertical.trajectory.apogee_m), 1e-9);
    EXPECT_LT(
        relative(plane.trajectory.burnout_velocity_m_s, vertical.trajectory.burnout_velocity_m_s),
        1e-9);
    EXPECT_NEAR(plane.liftoff_time_s, vertical.liftoff_time_s, 1e-12);
    EXPECT_LT(std::abs(plane.downrange_at_apogee_m), 1e-9 * plane.trajectory.apogee_m);
    EXPECT_NEAR(plane.flight_path_angle_at_burnout_deg, 90.0, 1e-9);
  }
}

TEST(PlaneFlight, StraightUpIsTheVerticalConstantFlowFlight) {
  const CaseSpec c = m1670_case({});
  const FlightModel f = flight_model(c);
  const double mdot = 2.0 * f.m_o * f.gravity->at(0.0) / f.launch_exhaust_velocity();
  const Trajectory vertical =
      fly_adaptive(f, BurnProgram::kConstantFlow, mdot, adaptive_settings(c));
  const PlaneFlight plane = fly_plane(
      plane_model(c), {PlaneBurn::Law::kConstantFlow, mdot, nullptr}, adaptive_settings(c));
  EXPECT_LT(relative(plane.trajectory.apogee_m, vertical.apogee_m), 1e-9);
  EXPECT_LT(relative(plane.trajectory.burn_time_s, vertical.burn_time_s), 1e-9);
}

TEST(PlaneFlight, ApogeeFallsAsTheElevationDrops) {
  double last = 0.0;
  for (const char* e : {"90", "85", "80", "70"}) {
    const PlaneFlight f = fly_motor_plane(m1670_case(
        with(kFinned, {std::string("launch.elevation_deg=") + e, "launch.rail_length_m=3"})));
    if (last > 0.0) {
      EXPECT_LT(f.trajectory.apogee_m, last) << e << " deg";
    }
    last = f.trajectory.apogee_m;
    EXPECT_GT(f.impact_range_m, f.downrange_at_apogee_m - 1e-6) << e << " deg";
  }
}

TEST(PlaneFlight, ALongerRailGivesAHigherRailExitSpeed) {
  double last = -1.0;
  for (const char* rail : {"0", "1", "3", "6"}) {
    const PlaneFlight f = fly_motor_plane(m1670_case(
        with(kFinned, {"launch.elevation_deg=85", std::string("launch.rail_length_m=") + rail})));
    EXPECT_GT(f.rail_exit_velocity_m_s, last) << rail << " m";
    EXPECT_GE(f.rail_exit_time_s, f.liftoff_time_s);
    last = f.rail_exit_velocity_m_s;
  }
}

// A rocket leaning downrange in a wind blowing downrange turns into the wind (uprange): the
// stiffer its static margin, the sooner, so the less far downrange its apogee.
TEST(PlaneFlight, ALargerStaticMarginTurnsFasterIntoTheWind) {
  double last = 1e300;
  for (const char* margin : {"1", "1.85", "3"}) {
    std::vector<std::string> sets = kFinned;
    sets[1] = std::string("vehicle.static_margin_cal=") + margin;
    const PlaneFlight f = fly_motor_plane(m1670_case(
        with(sets, {"launch.elevation_deg=85", "launch.rail_length_m=3", "wind.speed_m_s=6"})));
    EXPECT_LT(f.downrange_at_apogee_m, last) << margin << " cal";
    last = f.downrange_at_apogee_m;
  }
}

// In calm air the rigid body lags the turning velocity only by its pitch dynamics; with its lift
// at one point (K_d = CN_alpha x_cp^2, so the pitch-rate force does not resist the turn) the
// stiffer it is, the less it lags: it approaches the gravity turn (short of it: the body follows
// the air at its centre of pressure, not at its centre of mass; tests/test_plane_reference.cpp).
TEST(PlaneFlight, AStiffRocketWithItsLiftAtOnePointApproachesThePointMassInCalmAir) {
  const std::vector<std::string> launch = {"launch.elevation_deg=80", "launch.rail_length_m=3"};
  const PlaneFlight point = fly_motor_plane(m1670_case(launch));
  const double x_cp = 1.85 * 0.098;
  double last_gap = 1e300;
  for (double cn : {10.0, 160.0, 2560.0}) {
    const PlaneFlight f = fly_motor_plane(
        m1670_case(with(launch, {fmt::format("vehicle.normal_force_slope_per_rad={}", cn),
                                 "vehicle.static_margin_cal=1.85",
                                 fmt::format("vehicle.pitch_damping_m2={}", cn * x_cp * x_cp),
                                 "vehicle.pitch_inertia_kg_m2=7.5975"})));
    const double gap = std::abs(f.downrange_at_apogee_m - point.downrange_at_apogee_m) +
                       std::abs(f.trajectory.apogee_m - point.trajectory.apogee_m);
    EXPECT_LT(gap, last_gap) << "CN_alpha " << cn;
    last_gap = gap;
  }
  EXPECT_LT(last_gap, 2e-2 * point.downrange_at_apogee_m);
}

}  // namespace
}  // namespace apogee

// The equations of motion in the launch plane (models/plane_model.hpp; docs/theory/plane.md),
// term by term against their closed forms: the point mass, the normal force and its moment at
// the centre of pressure, the pitch damping, the rail and the fall.

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "apogee/models/plane_model.hpp"

namespace apogee {
namespace {

// Constant air (rho 1.2 kg/m^3, a 340 m/s), g 9.8, Cd 0.5, 0.1 m across, 10 kg dry, 12 kg full.
PlaneModel model(bool rigid, double wind_m_s = 0.0) {
  PlaneModel p;
  AirState air{};
  air.density_kg_m3 = 1.2;
  air.pressure_Pa = 101325.0;
  air.temperature_K = 288.15;
  air.speed_of_sound_m_s = 340.0;
  p.flight.atmosphere = std::make_shared<ConstantAtmosphere>(air);
  p.flight.gravity = std::make_shared<ConstantGravity>(9.8);
  p.flight.thrust = std::make_shared<ConstantJet>(2000.0);
  p.flight.drag = std::make_shared<ConstantDragCoefficient>(0.5);
  p.flight.m_o = 12.0;
  p.flight.m_r = 10.0;
  p.diameter_m = 0.1;
  p.flight.area_m2 = M_PI * 0.05 * 0.05;
  p.rail = {80.0, 2.0};
  p.wind = Wind(wind_m_s);
  if (rigid)
    p.stability = PitchStability{10.0, 2.0, 3.0, 5.0, 0.05};
  return p;
}

PlaneState state(double vx, double vz, double theta, double omega, double m = 11.0) {
  PlaneState x;
  x << 0.0, 100.0, vx, vz, theta, omega, m;
  return x;
}

TEST(PlaneModel, StraightUpTheRailIsExactlyVertical) {
  const LaunchRail rail{90.0, 1.0};
  EXPECT_EQ(rail.direction()[0], 0.0);
  EXPECT_EQ(rail.direction()[1], 1.0);
  EXPECT_NEAR((LaunchRail{30.0, 1.0}.direction()[0]), std::sqrt(3.0) / 2.0, 1e-15);
  EXPECT_DOUBLE_EQ(cylinder_gyration_m2(0.4, 3.0), 0.01 + 0.75);
}

// A rigid body flying along its axis in calm air with no pitch rate feels what the point mass
// feels: thrust and drag along the axis, gravity, no moment.
TEST(PlaneModel, TheRigidBodyAtZeroAngleOfAttackIsThePointMass) {
  const double theta = 1.2;
  const PlaneState x = state(100.0 * std::cos(theta), 100.0 * std::sin(theta), theta, 0.0);
  const PlaneModel rigid = model(true), point = model(false);
  const Propulsion thrust{500.0, 0.25};
  const PlaneAir a = plane_air(rigid, x);
  EXPECT_NEAR(a.alpha_rad, 0.0, 1e-15);
  const PlaneState r = plane_rate(rigid, x, a, thrust), q = plane_rate(point, x, a, thrust);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(r[i], q[i], 1e-12 * (1.0 + std::abs(q[i]))) << i;
  EXPECT_NEAR(r[kPitchRate], 0.0, 1e-12);
  const double drag = 0.5 * 1.2 * 1e4 * rigid.flight.area_m2 * 0.5;
  EXPECT_NEAR(q[kVz], (500.0 - drag) / 11.0 * std::sin(theta) - 9.8, 1e-12);
  EXPECT_EQ(q[kPlaneMass], -0.25);
}

// At an angle of attack alpha the normal force is -q S CN_alpha alpha along n and its moment
// x_cp times it (x_cp = -2 cal): restoring (it turns the axis towards the air-relative velocity).
TEST(PlaneModel, TheNormalForceAndItsMomentRestore) {
  const PlaneModel p = model(true);
  const double theta = 1.0, alpha = 0.1, speed = 200.0;
  const PlaneState x =
      state(speed * std::cos(theta + alpha), speed * std::sin(theta + alpha), theta, 0.0);
  const PlaneAir a = plane_air(p, x);
  EXPECT_NEAR(a.alpha_rad, alpha, 1e-14);
  const PlaneState r = plane_rate(p, x, a, Propulsion{0.0, 0.0});
  const double qs = 0.5 * 1.2 * speed * speed * p.flight.area_m2;
  const double normal = -qs * 10.0 * alpha;
  const double axial = -qs * 0.5;
  const double ex = std::cos(theta), ez = std::sin(theta);
  EXPECT_NEAR(r[kVx], (axial * ex - normal * ez) / 11.0, 1e-10);
  EXPECT_NEAR(r[kVz], (axial * ez + normal * ex) / 11.0 - 9.8, 1e-10);
  const double inertia = 5.0 + 1.0 * 0.05;
  EXPECT_NEAR(r[kPitchRate], -0.2 * normal / inertia, 1e-10);
  EXPECT_GT(r[kPitchRate], 0.0);
}

// A pitch rate omega, along the axis in calm air: the damping moment -rho |w| S K_d omega / 2,
// the force -rho |w| S CN_alpha x_cp omega / 2 along n, and -(dI/dt) omega while burning.
TEST(PlaneModel, PitchDampingAndTheInertiaRate) {
  const PlaneModel p = model(true);
  const double theta = 1.0, omega = 0.3, speed = 150.0;
  const PlaneState x = state(speed * std::cos(theta), speed * std::sin(theta), theta, omega);
  const PlaneAir a = plane_air(p, x);
  const double mdot = 0.4;
  const PlaneState r = plane_rate(p, x, a, Propulsion{800.0, mdot});
  const double half_rho_w_s = 0.5 * 1.2 * speed * p.flight.area_m2;
  const double inertia = 5.0 + 1.0 * 0.05, inertia_rate = -mdot * 0.05;
  EXPECT_NEAR(r[kPitchRate], (-half_rho_w_s * 3.0 * omega - inertia_rate * omega) / inertia, 1e-12);
  const double force_n = -half_rho_w_s * 10.0 * (-0.2) * omega;
  const double drag = 0.5 * 1.2 * speed * speed * p.flight.area_m2 * 0.5;
  EXPECT_NEAR(r[kVx], ((800.0 - drag) * std::cos(theta) - force_n * std::sin(theta)) / 11.0, 1e-10);
  EXPECT_EQ(r[kPitch], omega);
}

// On the rail only the force along it moves the rocket, and a rocket at rest is not pulled back.
TEST(PlaneModel, TheRailHoldsTheRocketAtRestAndGuidesItAfter) {
  const PlaneModel p = model(true, 4.0);
  PlaneState rest = state(0.0, 0.0, p.rail.elevation_rad(), 0.0, 12.0);
  rest[kHeight] = 0.0;
  const PlaneAir a = plane_air(p, rest);
  EXPECT_NEAR(a.speed_m_s, 4.0, 1e-15);  // the wind's drag at rest
  const PlaneState held = rail_rate(p, rest, a, Propulsion{50.0, 0.1});
  EXPECT_EQ(held[kVx], 0.0);
  EXPECT_EQ(held[kVz], 0.0);
  const PlaneState moving = rail_rate(p, rest, a, Propulsion{300.0, 0.1});
  const double along = (300.0 - a.drag_N - 12.0 * 9.8 * std::sin(p.rail.elevation_rad())) / 12.0;
  EXPECT_NEAR(moving[kVx], along * std::cos(p.rail.elevation_rad()), 1e-12);
  EXPECT_NEAR(moving[kVz], along * std::sin(p.rail.elevation_rad()), 1e-12);
  EXPECT_EQ(moving[kPitchRate], 0.0);
}

// The fall: the drag against the air-relative velocity, the attitude held.
TEST(PlaneModel, TheFallDragsAgainstTheAirRelativeVelocity) {
  const PlaneModel p = model(true, 6.0);
  const PlaneState x = state(20.0, -50.0, 3.0, 0.7, 10.0);
  const PlaneAir a = plane_air(p, x);
  const PlaneState r = fall_rate(p, x, a);
  const double wx = 14.0, wz = -50.0, w = std::hypot(wx, wz);
  const double k = 0.5 * 1.2 * w * p.flight.area_m2 * 0.5 / 10.0;
  EXPECT_NEAR(r[kVx], -k * wx, 1e-12);
  EXPECT_NEAR(r[kVz], -k * wz - 9.8, 1e-12);
  EXPECT_EQ(r[kPitch], 0.0);
  EXPECT_EQ(r[kPitchRate], 0.0);
  EXPECT_EQ(r[kPlaneMass], 0.0);
}

}  // namespace
}  // namespace apogee

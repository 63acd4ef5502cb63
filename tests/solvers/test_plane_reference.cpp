// The reference integration of the flight in the pitch plane (tests/support/plane_reference.hpp),
// tested on its own: the basis of its accuracy (order 4 under step halving, and the error at its
// default step below 1e-8 relative, a margin of 100 for the library's 1e-6 comparison), its
// agreement with the library's vertical motor flight at 90 degrees, and the physics of the
// contract (docs/theory/plane.md) that the library's plane flight must show as well.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "apogee/models/drag.hpp"
#include "apogee/models/flight_model.hpp"
#include "apogee/models/motor.hpp"
#include "apogee/models/paper_model.hpp"
#include "apogee/models/thrust.hpp"
#include "apogee/solvers/adaptive_flight.hpp"
#include "apogee/solvers/motor_flight.hpp"
#include "support/plane_reference.hpp"

namespace apogee::testing_support {
namespace {

const PlaneReferenceCase& named(const std::string& name) {
  for (const PlaneReferenceCase& c : kPlaneReferenceCases)
    if (name == c.name)
      return c;
  throw std::invalid_argument(name);
}

PlaneReferenceResult fly(const PlaneReferenceInput& in, double step_s = kDefaultStep_s,
                         bool to_impact = true) {
  return fly_plane_reference(in, {step_s, to_impact});
}

PlaneReferenceInput input(const std::string& name) {
  return plane_reference_input(named(name));
}

// The compared outputs of a flight.
std::vector<double> compared(const PlaneReferenceResult& r) {
  return {r.apogee_m, r.downrange_at_apogee_m, r.rail_exit_velocity_m_s, r.impact_range_m};
}
const char* const kComparedNames[] = {"apogee", "downrange at apogee", "rail exit speed",
                                      "impact range"};

// Flies `in` at the steps 4h, 2h, h and h/2 (h the default) and checks, per compared output:
// the differences of successive halvings from 4h shrink ~16x (order 4: 12 to 20; the steps
// above 4h straddle the M1670's 8 ms row interval, and differences below 2e-12 relative are the
// rounding of the state's sums, which grows to 2e-13 of the apogee at h/8), and the error at h,
// estimated by Richardson as 16/15 of Q(h) - Q(h/2), is below 1e-8 of the output (or of 1 m for a
// downrange near the pad).
void expect_converged(const std::string& name, const PlaneReferenceInput& in) {
  std::vector<std::vector<double>> q;
  for (double k : {4.0, 2.0, 1.0, 0.5}) {
    const PlaneReferenceResult r = fly(in, k * kDefaultStep_s);
    EXPECT_EQ(r.tail_first_crossings, 0) << name;
    q.push_back(compared(r));
  }
  for (std::size_t i = 0; i < q[0].size(); ++i) {
    const double d1 = q[0][i] - q[1][i], d2 = q[1][i] - q[2][i];
    const double error = 16.0 / 15.0 * std::abs(q[2][i] - q[3][i]);
    const double scale = std::max(std::abs(q[2][i]), 1.0);
    SCOPED_TRACE(fmt::format("{}: {} {:.12g}, halving differences {:.3g} {:.3g}, error {:.3g}",
                             name, kComparedNames[i], q[2][i], d1, d2, error / scale));
    EXPECT_LT(error, 1e-8 * scale);
    if (std::abs(d2) < 2e-12 * scale)
      continue;  // the ratio would be the rounding's (the apogee's, ~1e-9 m, in some cases)
    EXPECT_GT(d1 / d2, 12.0);
    EXPECT_LT(d1 / d2, 20.0);
  }
}

TEST(PlaneReference, FourthOrderAndConvergedAtItsStepInWind) {
  expect_converged("m1670_e85_r2_wind+5", input("m1670_e85_r2_wind+5"));
}

TEST(PlaneReference, EveryCaseConvergedAtItsStepSlow) {
  for (const PlaneReferenceCase& c : kPlaneReferenceCases)
    expect_converged(c.name, plane_reference_input(c));
}

// ---- Straight up, no rail, no wind: the library's vertical flight (tested on its own) ---------

// The library's vertical flight model of the case's rocket, as src/case/case_spec.cpp builds it
// from a spec, with the case's air and gravity.
FlightModel vertical_model(const PlaneReferenceInput& in, std::shared_ptr<const Thrust> thrust,
                           double m_o, double m_r) {
  FlightModel f;
  f.atmosphere = in.atmosphere;
  f.gravity = in.gravity;
  f.thrust = std::move(thrust);
  f.drag = std::make_shared<ConstantDragCoefficient>(in.rocket.drag_coefficient);
  f.m_o = m_o;
  f.m_r = m_r;
  f.area_m2 = cross_section_area(in.rocket.diameter_m);
  return f;
}

PlaneReferenceInput straight_up(const std::string& name, bool point_mass) {
  PlaneReferenceInput in = input(name);
  in.launch = {90.0, 0.0};
  in.rocket.point_mass = point_mass;
  return in;
}

// Tolerances 1e-13 relative per step: the library's apogee to ~1e-12, far inside the 1e-8.
const AdaptiveSettings kTight{1e-13, 1e-10, 1000000};

TEST(PlaneReference, StraightUpIsTheLibrarysVerticalMotorFlight) {
  for (double scale : {1.0, 1.3}) {
    for (bool point_mass : {false, true}) {
      PlaneReferenceInput in = straight_up("m1670_e85_r3_calm", point_mass);
      auto& curve = std::get<PlaneMotorCurve>(in.burn);
      curve.time_scale = scale;
      const Motor motor{"M1670", ThrustCurve(curve.time_s, curve.thrust_N),
                        curve.propellant_mass_kg, curve.total_mass_kg, ""};
      const double m_o = in.rocket.dry_mass_kg + motor.total_mass_kg;
      const FlightModel f = vertical_model(in, std::make_shared<MotorExhaust>(motor), m_o,
                                           m_o - motor.propellant_mass_kg);
      const MotorFlight lib = fly_motor(f, motor, scale, kTight);
      const PlaneReferenceResult r = fly(in, kDefaultStep_s, false);
      SCOPED_TRACE(fmt::format("time scale {}, point mass {}", scale, point_mass));
      EXPECT_NEAR(r.apogee_m, lib.trajectory.apogee_m, 1e-8 * lib.trajectory.apogee_m);
      EXPECT_NEAR(r.apogee_time_s, lib.trajectory.apogee_time_s(), 1e-8 * r.apogee_time_s);
      EXPECT_NEAR(r.liftoff_time_s, lib.liftoff_time_s, 1e-12);
      EXPECT_EQ(r.burnout_time_s, scale * curve.time_s.back());
      EXPECT_NEAR(r.downrange_at_apogee_m, 0.0, 1e-9);
      EXPECT_NEAR(r.flight_path_angle_at_burnout_deg, 90.0, 1e-9);
    }
  }
}

TEST(PlaneReference, StraightUpIsTheLibrarysVerticalConstantFlow) {
  const PlaneReferenceInput in = straight_up("flow_e85_r3_calm_point_mass", true);
  const auto& flow = std::get<PlaneConstantFlow>(in.burn);
  const double m_r = in.rocket.dry_mass_kg + flow.empty_mass_kg;
  const FlightModel f = vertical_model(in, std::make_shared<ConstantJet>(flow.exhaust_velocity_m_s),
                                       m_r + flow.propellant_mass_kg, m_r);
  const Trajectory lib = fly_adaptive(f, BurnProgram::kConstantFlow, flow.mass_flow_kg_s, kTight);
  const PlaneReferenceResult r = fly(in, kDefaultStep_s, false);
  EXPECT_NEAR(r.apogee_m, lib.apogee_m, 1e-8 * lib.apogee_m);
  EXPECT_NEAR(r.apogee_time_s, lib.apogee_time_s(), 1e-8 * r.apogee_time_s);
  EXPECT_NEAR(r.burnout_time_s, lib.burn_time_s, 1e-12);
}

// ---- The physics of the contract (docs/theory/plane.md) ---------------------------------------

// Events in their order, every case (at 4 steps in 1, errors ~1e-9: the order does not need more).
TEST(PlaneReference, EveryCaseFliesItsPhasesInOrder) {
  for (const PlaneReferenceCase& c : kPlaneReferenceCases) {
    const PlaneReferenceResult r = fly(plane_reference_input(c), 4.0 * kDefaultStep_s);
    SCOPED_TRACE(c.name);
    EXPECT_LT(r.liftoff_time_s, r.rail_exit_time_s);
    EXPECT_LT(r.rail_exit_time_s, r.burnout_time_s);
    EXPECT_LT(r.burnout_time_s, r.apogee_time_s);
    EXPECT_LT(r.apogee_time_s, r.impact_time_s);
    EXPECT_GT(r.rail_exit_velocity_m_s, 20.0);  // the cases leave their rails at 23 to 37 m/s
    EXPECT_EQ(r.max_angle_of_attack_deg == 0.0, c.point_mass);
  }
}

// Flights of `in` to the apogee, `set` applied with each value in turn: their `get`.
template <class Set, class Get>
std::vector<double> sweep(PlaneReferenceInput in, std::initializer_list<double> values, Set set,
                          Get get) {
  std::vector<double> out;
  for (double v : values) {
    set(in, v);
    out.push_back(get(fly(in, kDefaultStep_s, false)));
  }
  return out;
}

// Each of `v` above the one before (rising) or below it.
void expect_monotone(const std::vector<double>& v, bool rising) {
  for (std::size_t i = 1; i < v.size(); ++i)
    EXPECT_GT(rising ? v[i] - v[i - 1] : v[i - 1] - v[i], 0.0)
        << fmt::format("{}", fmt::join(v, " "));
}

TEST(PlaneReference, ApogeeFallsAsTheElevationDrops) {
  for (bool point_mass : {false, true}) {
    PlaneReferenceInput in = input("m1670_e85_r3_calm");
    in.rocket.point_mass = point_mass;
    const std::vector<double> apogee = sweep(
        in, {90.0, 85.0, 80.0},
        [](PlaneReferenceInput& i, double e) { i.launch.elevation_deg = e; },
        [](const PlaneReferenceResult& r) { return r.apogee_m; });
    expect_monotone(apogee, false);
  }
}

TEST(PlaneReference, LongerRailLeavesItFaster) {
  const auto rail = [](PlaneReferenceInput& i, double l) { i.launch.rail_length_m = l; };
  const auto speed = sweep(input("m1670_e85_r3_calm"), {1.0, 2.0, 3.0, 5.0}, rail,
                           [](const PlaneReferenceResult& r) { return r.rail_exit_velocity_m_s; });
  const auto time = sweep(input("m1670_e85_r3_calm"), {1.0, 2.0, 3.0, 5.0}, rail,
                          [](const PlaneReferenceResult& r) { return r.rail_exit_time_s; });
  expect_monotone(speed, true);
  expect_monotone(time, true);
}

// A wind blowing downrange (W > 0) turns the rocket into it, upwind (-x): the larger the static
// margin, the more, so the smaller the downrange at the apogee; a wind blowing uprange (W < 0)
// the other way.
TEST(PlaneReference, LargerMarginTurnsFurtherIntoTheWind) {
  for (double wind : {5.0, -5.0}) {
    PlaneReferenceInput in = input("m1670_e85_r3_calm");
    in.wind.speed_m_s = wind;
    const std::vector<double> downrange = sweep(
        in, {1.0, 1.85, 3.0},
        [](PlaneReferenceInput& i, double margin) { i.rocket.static_margin_cal = margin; },
        [](const PlaneReferenceResult& r) { return r.downrange_at_apogee_m; });
    expect_monotone(downrange, wind < 0.0);  // the way the rocket turns
  }
  // And the wind moves the apogee into it from the calm air's.
  const double calm = fly(input("m1670_e85_r3_calm"), kDefaultStep_s, false).downrange_at_apogee_m;
  EXPECT_LT(fly(input("m1670_e85_r2_wind+5"), kDefaultStep_s, false).downrange_at_apogee_m, calm);
  EXPECT_GT(fly(input("m1670_e85_r5_wind-5"), kDefaultStep_s, false).downrange_at_apogee_m, calm);
}

// Differences from the point mass of the rocket made stiffer by `stiffen` at k = 1, 4, 16, 64.
template <class Stiffen>
std::vector<std::vector<double>> from_point_mass(Stiffen stiffen) {
  PlaneReferenceInput in = input("m1670_e85_r3_calm");
  in.rocket.point_mass = true;
  const PlaneReferenceResult point = fly(in, kDefaultStep_s, false);
  in.rocket.point_mass = false;
  std::vector<std::vector<double>> out;
  for (double k : {1.0, 4.0, 16.0, 64.0}) {
    PlaneReferenceInput stiff = in;
    stiffen(stiff.rocket, k);
    const PlaneReferenceResult r = fly(stiff, kDefaultStep_s, false);
    out.push_back({r.apogee_m - point.apogee_m,
                   r.downrange_at_apogee_m - point.downrange_at_apogee_m,
                   r.max_angle_of_attack_deg});
  }
  return out;
}

// In calm air a stiff, well-damped rocket approaches the point mass: its lift at one point, the
// centre of pressure (K_d = CN_alpha x_cp^2, the least K_d of a rocket of that CN_alpha and
// margin), and CN_alpha, K_d grown by k or the inertia shrunk by k (both raise the damping ratio
// as sqrt(k)). The differences in apogee and downrange shrink with k, though not to 0: the stiff
// body follows the air at its centre of pressure, not at its centre of mass, an angle of attack
// x_cp omega / |w| at the centre of mass that leaves 1 to 4 m in apogee and 9 to 14 m in
// downrange at k = 1024. The damping force's -rho |w| S CN_alpha x_cp omega / 2 is what cancels
// the pitch-rate force at K_d = CN_alpha x_cp^2: with its sign turned this test fails (checked).
TEST(PlaneReference, StiffWellDampedRocketApproachesThePointMass) {
  const auto lift_at_the_cp = [](PlaneRocket& r) {
    const double x_cp = r.static_margin_cal * r.diameter_m;
    r.pitch_damping_m2 = r.normal_force_slope_per_rad * x_cp * x_cp;
  };
  const auto more_lift = [&](PlaneRocket& r, double k) {
    r.normal_force_slope_per_rad *= k;
    lift_at_the_cp(r);
  };
  const auto less_inertia = [&](PlaneRocket& r, double k) {
    lift_at_the_cp(r);
    r.pitch_inertia_kg_m2 /= k;
  };
  for (const auto& d : {from_point_mass(more_lift), from_point_mass(less_inertia)}) {
    for (std::size_t i = 1; i < d.size(); ++i) {
      SCOPED_TRACE(fmt::format("apogee {} downrange {} max alpha {}", d[i][0], d[i][1], d[i][2]));
      EXPECT_LT(std::abs(d[i][0]), std::abs(d[i - 1][0]));
      EXPECT_LT(std::abs(d[i][1]), std::abs(d[i - 1][1]));
      EXPECT_LT(d[i][2], d[i - 1][2]);
    }
    EXPECT_LT(std::abs(d.back()[0]), 0.75 * std::abs(d.front()[0]));
    EXPECT_LT(std::abs(d.back()[1]), 0.5 * std::abs(d.front()[1]));
  }
}

// The pitch-rate force of a rocket whose lift is not at one point (nose and fins, K_d above
// CN_alpha x_cp^2): turning at omega with no moment (the stiff limit) leaves the normal force
// rho |w| S omega (K_d - CN_alpha x_cp^2) / (2 x_cp), which opposes the gravity turn and grows
// with the lift. So CN_alpha and K_d grown together by k turn the rocket less: the apogee rises
// and the downrange falls, away from the point mass.
TEST(PlaneReference, PitchRateForceOfANoseAndFinsRocketResistsTheTurn) {
  const auto d = from_point_mass([](PlaneRocket& r, double k) {
    r.normal_force_slope_per_rad *= k;
    r.pitch_damping_m2 *= k;
  });
  for (std::size_t i = 1; i < d.size(); ++i) {
    SCOPED_TRACE(fmt::format("apogee {} downrange {}", d[i][0], d[i][1]));
    EXPECT_GT(d[i][0], d[i - 1][0]);
    EXPECT_LT(d[i][1], d[i - 1][1]);
  }
}

TEST(PlaneReference, RefusesAPointMassInWind) {
  PlaneReferenceInput in = input("m1670_e85_r3_calm_point_mass");
  in.wind.speed_m_s = 1.0;
  EXPECT_THROW(fly(in), std::invalid_argument);
}

TEST(PlaneReference, RefusesAPointMassOffNoRailBelowTheVertical) {
  PlaneReferenceInput in = input("m1670_e85_r3_calm_point_mass");
  in.launch.rail_length_m = 0.0;
  EXPECT_THROW(fly(in), std::invalid_argument);
}

}  // namespace
}  // namespace apogee::testing_support

// The equations of motion in the launch plane (docs/theory/plane.md, sections 3-5).

#include "apogee/models/plane_model.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace apogee {

Eigen::Vector2d LaunchRail::direction() const {
  if (elevation_deg == 90.0)
    return {0.0, 1.0};
  return {std::cos(elevation_rad()), std::sin(elevation_rad())};
}

double cylinder_gyration_m2(double diameter_m, double length_m) {
  return diameter_m * diameter_m / 16.0 + length_m * length_m / 12.0;
}

std::string PlaneModel::description() const {
  const std::string launch = fmt::format("from a {} m rail at {} deg elevation, {}", rail.length_m,
                                         rail.elevation_deg, wind.description());
  if (!stability) {
    return "flight in the launch plane " + launch +
           ": a point mass whose thrust and drag lie along its velocity (a gravity turn; no "
           "stability keys)";
  }
  const PitchStability& s = *stability;
  return fmt::format(
      "flight in the launch plane {}: a rigid body pitching in the plane, CN_alpha {} /rad at a "
      "static margin of {} cal, pitch damping K_d {} m^2, pitch inertia {} kg m^2 plus the "
      "propellant's m_p k^2 (k^2 {} m^2)",
      launch, s.normal_force_slope_per_rad, s.static_margin_cal, s.pitch_damping_m2,
      s.pitch_inertia_kg_m2, s.propellant_gyration_m2);
}

Eigen::Vector2d plane_axis(const PlaneModel& p, const PlaneState& x) {
  if (p.stability)
    return {std::cos(x[kPitch]), std::sin(x[kPitch])};
  const Eigen::Vector2d v(x[kVx], x[kVz]);
  const double speed = v.norm();
  if (speed > 0.0)
    return v / speed;
  return p.rail.direction();
}

PlaneAir plane_air(const PlaneModel& p, const PlaneState& x) {
  const FlightModel& f = p.flight;
  const double z = x[kHeight];
  const double z_air =
      std::clamp(z, f.atmosphere->min_altitude_m(), f.atmosphere->max_altitude_m());
  const AirState air = f.atmosphere->at(z_air);
  PlaneAir a;
  a.wx_m_s = x[kVx] - p.wind.speed(z);
  a.wz_m_s = x[kVz];
  a.speed_m_s = std::hypot(a.wx_m_s, a.wz_m_s);
  if (p.stability) {
    const Eigen::Vector2d e = plane_axis(p, x);
    const double w_axial = a.wx_m_s * e[0] + a.wz_m_s * e[1];
    const double w_normal = -a.wx_m_s * e[1] + a.wz_m_s * e[0];
    a.alpha_rad = std::atan2(w_normal, w_axial);
  }
  a.density_kg_m3 = air.density_kg_m3;
  a.dynamic_pressure_Pa = 0.5 * air.density_kg_m3 * a.speed_m_s * a.speed_m_s;
  a.mach = a.speed_m_s / air.speed_of_sound_m_s;
  const double cd = f.drag->at(std::isfinite(a.mach) ? a.mach : 0.0);
  a.drag_constant_kg_m = 0.5 * cd * air.density_kg_m3 * f.area_m2;
  a.drag_N = a.dynamic_pressure_Pa * f.area_m2 * cd;
  a.exhaust_velocity_m_s = f.thrust->exhaust_velocity(air.pressure_Pa);
  a.gravity_m_s2 = f.gravity->at(z);
  return a;
}

namespace {

// The rigid body's normal force (along n) and moment about the centre of mass (section 3).
struct NormalLoads {
  double force_N = 0, moment_N_m = 0;
};

NormalLoads normal_loads(const PlaneModel& p, const PlaneState& x, const PlaneAir& a) {
  const PitchStability& s = *p.stability;
  const double S = p.flight.area_m2;
  const double x_cp = -s.static_margin_cal * p.diameter_m;
  const double omega = x[kPitchRate];
  const double normal = -a.dynamic_pressure_Pa * S * s.normal_force_slope_per_rad * a.alpha_rad;
  const double half_rho_w_S = 0.5 * a.density_kg_m3 * a.speed_m_s * S;
  NormalLoads out;
  out.force_N = normal - half_rho_w_S * s.normal_force_slope_per_rad * x_cp * omega;
  out.moment_N_m = x_cp * normal - half_rho_w_S * s.pitch_damping_m2 * omega;
  return out;
}

}  // namespace

PlaneState plane_rate(const PlaneModel& p, const PlaneState& x, const PlaneAir& a,
                      const Propulsion& thrust) {
  const double m = x[kPlaneMass];
  const Eigen::Vector2d e = plane_axis(p, x);
  const Eigen::Vector2d n(-e[1], e[0]);
  Eigen::Vector2d force = (thrust.thrust_N - a.drag_N) * e;
  force[1] -= m * a.gravity_m_s2;
  PlaneState rate = PlaneState::Zero();
  if (p.stability) {
    const PitchStability& s = *p.stability;
    const NormalLoads loads = normal_loads(p, x, a);
    force += loads.force_N * n;
    const double propellant_kg = m - p.flight.m_r;
    const double inertia = s.pitch_inertia_kg_m2 + propellant_kg * s.propellant_gyration_m2;
    const double inertia_rate = -thrust.mass_flow_kg_s * s.propellant_gyration_m2;  // dI/dt
    rate[kPitch] = x[kPitchRate];
    rate[kPitchRate] = (loads.moment_N_m - inertia_rate * x[kPitchRate]) / inertia;
  }
  rate[kDownrange] = x[kVx];
  rate[kHeight] = x[kVz];
  rate[kVx] = force[0] / m;
  rate[kVz] = force[1] / m;
  rate[kPlaneMass] = -thrust.mass_flow_kg_s;
  return rate;
}

PlaneState fall_rate(const PlaneModel& /*p*/, const PlaneState& x, const PlaneAir& a) {
  const double m = x[kPlaneMass];
  const double k = a.speed_m_s > 0.0 ? a.drag_N / (m * a.speed_m_s) : 0.0;
  PlaneState rate = PlaneState::Zero();
  rate[kDownrange] = x[kVx];
  rate[kHeight] = x[kVz];
  rate[kVx] = -k * a.wx_m_s;
  rate[kVz] = -k * a.wz_m_s - a.gravity_m_s2;
  return rate;
}

double rail_force_N(const PlaneModel& p, const PlaneState& x, const PlaneAir& a, double thrust_N) {
  return thrust_N - a.drag_N - x[kPlaneMass] * a.gravity_m_s2 * p.rail.direction()[1];
}

PlaneState rail_rate(const PlaneModel& p, const PlaneState& x, const PlaneAir& a,
                     const Propulsion& thrust) {
  const Eigen::Vector2d e = p.rail.direction();
  const double u = x[kVx] * e[0] + x[kVz] * e[1];
  double along = rail_force_N(p, x, a, thrust.thrust_N) / x[kPlaneMass];
  if (u <= 0.0 && along < 0.0)
    along = 0.0;  // the rail holds it: it does not slide back
  PlaneState rate = PlaneState::Zero();
  rate[kDownrange] = x[kVx];
  rate[kHeight] = x[kVz];
  rate[kVx] = along * e[0];
  rate[kVz] = along * e[1];
  rate[kPlaneMass] = -thrust.mass_flow_kg_s;
  return rate;
}

}  // namespace apogee

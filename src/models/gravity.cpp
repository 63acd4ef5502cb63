// Gravity models (gravity.hpp): the paper's constant g and the inverse-square law.

#include "apogee/models/gravity.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace apogee {

std::string ConstantGravity::description() const {
  return fmt::format("constant gravity (the paper): {} m/s^2", g_);
}

InverseSquareGravity::InverseSquareGravity(double surface_m_s2, double radius_m,
                                           double launch_altitude_m)
    : g_s_(surface_m_s2), radius_(radius_m), z_launch_(launch_altitude_m) {
  if (!(surface_m_s2 > 0.0 && radius_m > 0.0 && radius_m + launch_altitude_m > 0.0)) {
    throw std::invalid_argument("InverseSquareGravity: needs g_s > 0, R > 0 and R + z_L > 0");
  }
}

double InverseSquareGravity::at(double h_m) const {
  const double x = radius_ / (radius_ + z_launch_ + h_m);
  return g_s_ * x * x;  // Newton: g_s (R / (R + z))^2
}

std::string InverseSquareGravity::description() const {
  return fmt::format(
      "inverse-square gravity: {} m/s^2 at radius {} m, launch site {} m above that surface", g_s_,
      radius_, z_launch_);
}

}  // namespace apogee
